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
  <!-- how long a pivot at DRIVE_SPEED_PERCENT takes per degree (630 ms a quarter turn) -->
  <assign name="TURN_MS_PER_DEGREE">7</assign>
  <assign name="SEEING_DISTANCE_CM">20</assign>
  <!-- messaging: queued messages, the largest payload accepted, the longest retry
       wait, and how long an attempt waits for the broker's answer (CONNACK) -->
  <assign name="MQTT_QUEUE_LIMIT">32</assign>
  <assign name="MQTT_PAYLOAD_LIMIT">1024</assign>
  <assign name="MQTT_MAX_BACKOFF_S">30</assign>
  <assign name="MQTT_CONNECT_TIMEOUT_S">5</assign>
  <!-- colc sim: 43.2 mm wheels on a 159 mm track: a pivot at 50 % speed turns a
       quarter turn in about 630 ms -->
  <simulation>
    <geometry wheel-diameter-mm="43.2" track-width-mm="159"/>
  </simulation>
</robot-configuration>
