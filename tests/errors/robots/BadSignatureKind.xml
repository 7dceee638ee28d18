<?xml version="1.0" encoding="UTF-8"?>
<robot-kind name="BadSignatureKind" target="arduino">
  <metamethod name="MoveForward">
    <doc>Takes a speed as well: not what the collection declares.</doc>
    <param name="time" type="int"/>
    <param name="speed" type="int"/>
    <body>delay(time);</body>
  </metamethod>
  <metamethod name="Touching" returns="int">
    <doc>Returns the wrong type.</doc>
    <body>return 1;</body>
  </metamethod>
</robot-kind>
