<?xml version="1.0" encoding="UTF-8"?>
<!-- Roles on metamethod parameters, under other names than the shipped kinds use:
     the check follows the roles, not the metamethod names. -->
<robot-kind name="TopicKind" target="arduino">
  <metamethod name="Listen">
    <doc>Subscribes, at most 8 bytes.</doc>
    <param name="filter" type="string" role="mqtt-filter" max-length="8"/>
    <body></body>
  </metamethod>
  <metamethod name="Tell">
    <doc>Publishes; the limit is a constant the configuration must assign.</doc>
    <param name="message" type="string"/>
    <param name="topic" type="string" role="mqtt-topic" max-length="TELL_LIMIT"/>
    <body></body>
  </metamethod>
</robot-kind>
