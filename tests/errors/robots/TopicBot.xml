<?xml version="1.0" encoding="UTF-8"?>
<robot-configuration name="TopicBot" kind="TopicKind">
  <assign name="TELL_LIMIT">4</assign>
</robot-configuration>
