<?xml version="1.0" encoding="UTF-8"?>
<!--
  The example Pi robot, after the first CommonLang implementation's: its BCM pins
  (PWM on GPIO12/13, the Pi's hardware-PWM pins; direction pins on 22-25; the
  HC-SR04 on 17 and 18), here wired to an L298N-style dual H-bridge, plus a bumper
  switch from GPIO27 to ground.
-->
<robot-configuration name="ExampleRaspberryPiRobot" kind="RaspberryPi">
  <doc>Pi driving base: L298N motor driver (left: enable GPIO12, GPIO22/24; right: enable GPIO13, GPIO23/25), HC-SR04 on GPIO17 (trigger) and GPIO18 (echo, through a 5 V to 3.3 V divider), bumper on GPIO27</doc>
  <assign name="LEFT_MOTOR_ENABLE_PIN">12</assign>
  <assign name="RIGHT_MOTOR_ENABLE_PIN">13</assign>
  <assign name="LEFT_MOTOR_FORWARD_PIN">22</assign>
  <assign name="LEFT_MOTOR_BACKWARD_PIN">24</assign>
  <assign name="RIGHT_MOTOR_FORWARD_PIN">23</assign>
  <assign name="RIGHT_MOTOR_BACKWARD_PIN">25</assign>
  <assign name="ULTRASONIC_TRIGGER_PIN">17</assign>
  <assign name="ULTRASONIC_ECHO_PIN">18</assign>
  <!-- -1 when no bumper is wired -->
  <assign name="BUMPER_PIN">27</assign>
  <!-- the L298N's enable inputs take a few kHz; software PWM keeps up with 1 kHz -->
  <assign name="PWM_FREQUENCY_HZ">1000</assign>
  <assign name="DRIVE_SPEED_PERCENT">50</assign>
  <!-- how long a pivot at DRIVE_SPEED_PERCENT takes per degree: 630 ms a quarter
       turn, as on the EV3 and the Shield-Bot, so one script turns alike on all -->
  <assign name="TURN_MS_PER_DEGREE">7</assign>
  <assign name="SEEING_DISTANCE_CM">20</assign>
  <!-- the HC-SR04 reaches 4 m; readings stop at 255 cm, as the EV3's sensor does,
       so one script reads the same number on both -->
  <assign name="ULTRASONIC_MAX_CM">255</assign>
  <!-- sound at about 20 degrees C, in cm/s -->
  <assign name="SPEED_OF_SOUND_CM_S">34326</assign>
  <!-- how long the program waits for the ranger's first echo when it starts -->
  <assign name="FIRST_ECHO_WAIT_MS">3</assign>
  <!-- how long without an echo before the ranger pings again (the sensor's longest is 38 ms) -->
  <assign name="ECHO_TIMEOUT_MS">100</assign>
  <!-- messaging: queued messages, the largest payload accepted, the longest retry
       wait, and how long an attempt waits for the broker's answer (CONNACK) -->
  <assign name="MQTT_QUEUE_LIMIT">32</assign>
  <assign name="MQTT_PAYLOAD_LIMIT">1024</assign>
  <assign name="MQTT_MAX_BACKOFF_S">30</assign>
  <assign name="MQTT_CONNECT_TIMEOUT_S">5</assign>
  <!-- colc sim: 65 mm wheels on a 120 mm track, geared motors of 88 rpm at full
       duty: a pivot at 50 % turns a quarter turn in about 630 ms -->
  <simulation>
    <geometry wheel-diameter-mm="65" track-width-mm="120"/>
    <pwm-response full-speed-rpm="88"/>
  </simulation>
</robot-configuration>
