<?xml version="1.0" encoding="UTF-8"?>
<!--
  A DFRobot Maqueen Lite as it comes from the box (DFRobot's wiki, ROB0148), with
  button A of the micro:bit as its bumper.
-->
<robot-configuration name="Maqueen1" kind="MicrobitMaqueen">
  <doc>Maqueen Lite: motor driver at I2C 0x10, HC-SR04 on P1 (trigger) and P2 (echo), line sensors on P13/P14, red LEDs on P8/P12, button A (P5) as the bumper</doc>
  <assign name="MOTOR_DRIVER_ADDRESS">16</assign>
  <assign name="BUMPER_PIN">5</assign>
  <assign name="LINE_LEFT_PIN">13</assign>
  <assign name="LINE_RIGHT_PIN">14</assign>
  <!-- the line sensors read 0 over a black line -->
  <assign name="LINE_LEVEL">0</assign>
  <assign name="LED_LEFT_PIN">8</assign>
  <assign name="LED_RIGHT_PIN">12</assign>
  <assign name="ULTRASONIC_TRIGGER_PIN">1</assign>
  <assign name="ULTRASONIC_ECHO_PIN">2</assign>
  <!-- 50 cm: a ReadSensors() listens at most 3.4 ms for an echo, about what the
       Shield-Bot's IR detectors take, so one script keeps time alike on both -->
  <assign name="ULTRASONIC_RANGE_CM">50</assign>
  <!-- half speed, as the other robots drive -->
  <assign name="DRIVE_SPEED">128</assign>
  <!-- how long a pivot at DRIVE_SPEED takes per degree: 630 ms a quarter turn, as
       on the EV3 and the Shield-Bot, so one script turns alike on all -->
  <assign name="TURN_MS_PER_DEGREE">7</assign>
  <assign name="SEEING_DISTANCE_CM">20</assign>
  <assign name="RADIO_GROUP">1</assign>
  <assign name="RADIO_QUEUE_LIMIT">8</assign>
  <!-- messaging: how long a poll waits for colc bridge's answer -->
  <assign name="MQTT_ANSWER_MS">50</assign>
  <!-- colc sim: 43 mm wheels on a 70 mm track; at DRIVE_SPEED (duty 128/255) a
       pivot turns a quarter turn in about 630 ms -->
  <simulation>
    <geometry wheel-diameter-mm="43" track-width-mm="70"/>
    <pwm-response full-speed-rpm="77.2"/>
  </simulation>
</robot-configuration>
