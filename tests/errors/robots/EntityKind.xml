<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE robot-kind [ <!ENTITY secret SYSTEM "file:///etc/passwd"> ]>
<robot-kind name="EntityKind" target="arduino">
  <globals>&secret;</globals>
</robot-kind>
