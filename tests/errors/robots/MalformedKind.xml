<?xml version="1.0" encoding="UTF-8"?>
<robot-kind name="MalformedKind" target="arduino">
  <metamethod name="MoveForward">
    <doc>Unclosed body.</doc>
    <body>delay(time);
  </metamethod>
</robot-kind>
