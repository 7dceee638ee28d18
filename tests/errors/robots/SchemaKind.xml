<?xml version="1.0" encoding="UTF-8"?>
<robot-kind name="SchemaKind" target="arduino">
  <metamethod name="moveForward">
    <doc>Lower-case metamethod names break the schema.</doc>
    <body>delay(1);</body>
  </metamethod>
  <metamethod name="Touching" returns="float">
    <doc>No such type.</doc>
    <body>return 1;</body>
  </metamethod>
</robot-kind>
