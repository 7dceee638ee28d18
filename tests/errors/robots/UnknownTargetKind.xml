<?xml version="1.0" encoding="UTF-8"?>
<robot-kind name="UnknownTargetKind" target="cobol"/>
