<?xml version="1.0" encoding="UTF-8"?>
<!-- A BOE Shield-Bot wired as in Parallax's "Robotics with the BOE Shield-Bot". -->
<robot-configuration name="ShieldBot1" kind="ArduinoShieldBot">
  <doc>Shield-Bot with servos on pins 13 (left) and 12 (right), whiskers on 7 and 5, IR pairs on 9/10 and 2/3, LED on 8</doc>
  <assign name="LEFT_SERVO_PIN">13</assign>
  <assign name="RIGHT_SERVO_PIN">12</assign>
  <assign name="LEFT_WHISKER_PIN">7</assign>
  <assign name="RIGHT_WHISKER_PIN">5</assign>
  <assign name="LEFT_IR_LED_PIN">9</assign>
  <assign name="LEFT_IR_RECEIVER_PIN">10</assign>
  <assign name="RIGHT_IR_LED_PIN">2</assign>
  <assign name="RIGHT_IR_RECEIVER_PIN">3</assign>
  <assign name="LED_PIN">8</assign>
  <assign name="IR_FREQUENCY_HZ">38000</assign>
  <assign name="SERIAL_BAUD">115200</assign>
  <!-- messaging through colc bridge: limits that fit the Uno's 2 KB of RAM -->
  <assign name="MQTT_TOPICS">4</assign>
  <assign name="MQTT_TOPIC_LIMIT">31</assign>
  <assign name="MQTT_QUEUE_LIMIT">4</assign>
  <assign name="MQTT_PAYLOAD_LIMIT">32</assign>
  <!-- the longest protocol line the board takes, marker and checksum included -->
  <assign name="MQTT_LINE_LIMIT">108</assign>
  <!-- how long a poll waits for the bridge's answer; the time between polls -->
  <assign name="MQTT_ANSWER_MS">50</assign>
  <assign name="MQTT_POLL_MS">20</assign>
  <!-- serial output held while the line is busy (Log, the bridge's lines): the
       largest of the examples (Messages) leaves 1356 of the Uno's 2048 bytes of
       RAM free; this takes 384 of them (with the core's 64 bytes, 20 log lines
       of 16 characters at once) and leaves the stack more than 900 -->
  <assign name="SERIAL_OUT_LIMIT">384</assign>
  <!-- servo calibration: 1500 us stops a wheel, +/-200 us is full speed -->
  <assign name="SERVO_STOP_US">1500</assign>
  <assign name="SERVO_SPEED_US">200</assign>
  <!-- how long a full-speed pivot takes per degree of turn (630 ms a quarter turn) -->
  <assign name="TURN_MS_PER_DEGREE">7</assign>
  <!-- colc sim: Parallax 66 mm wheels on a 106 mm track, 38 rpm at full speed: a
       full-speed pivot turns a quarter turn in about 630 ms -->
  <simulation>
    <geometry wheel-diameter-mm="66" track-width-mm="106"/>
    <servo-response full-speed-rpm="38"/>
  </simulation>
</robot-configuration>
