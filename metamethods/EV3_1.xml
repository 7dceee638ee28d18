<?xml version="1.0" encoding="UTF-8"?>
<robot-configuration name="EV3_1" kind="LegoMindstormsEV3">
  <doc>EV3 driving base: large motors on outA (left) and outB (right); touch on in1, ultrasonic on in2, gyro on in3, colour on in4</doc>
  <assign name="LEFT_MOTOR_PORT" type="string">outA</assign>
  <assign name="RIGHT_MOTOR_PORT" type="string">outB</assign>
  <assign name="TOUCH_PORT" type="string">in1</assign>
  <assign name="ULTRASONIC_PORT" type="string">in2</assign>
  <assign name="GYRO_PORT" type="string">in3</assign>
  <assign name="COLOR_PORT" type="string">in4</assign>
  <assign name="DRIVE_SPEED_PERCENT">50</assign>
  <!-- how long a pivot at DRIVE_SPEED_PERCENT takes for a quarter turn -->
  <assign name="TURN_MS_PER_90_DEGREES">600</assign>
  <assign name="SEEING_DISTANCE_CM">20</assign>
</robot-configuration>
