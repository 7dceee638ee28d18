<?xml version="1.0" encoding="UTF-8"?>
<!--
  A Shield-Bot chassis driven by a Wemos D1 mini (ESP8266) instead of the Uno.
  Pins are GPIO numbers (the D1 mini's labels in the comments); the servos take
  the 3.3 V signal directly and their own 5-6 V supply. No pin is left free for
  the IR pairs, so this robot has none. The WiFi network and the broker are
  build parameters of the kind (docs/wifi-robots.md), not part of this file.
-->
<robot-configuration name="ShieldBotWiFi1" kind="ESP8266ShieldBot">
  <doc>WiFi Shield-Bot on a Wemos D1 mini: servos on D5/D6 (GPIO14/12), whiskers on D1/D2 (GPIO5/4), LED on D7 (GPIO13)</doc>
  <assign name="LEFT_SERVO_PIN">14</assign>      <!-- D5 -->
  <assign name="RIGHT_SERVO_PIN">12</assign>     <!-- D6 -->
  <assign name="LEFT_WHISKER_PIN">5</assign>     <!-- D1, to ground when touching -->
  <assign name="RIGHT_WHISKER_PIN">4</assign>    <!-- D2, to ground when touching -->
  <assign name="LED_PIN">13</assign>             <!-- D7, through 220 ohm to ground -->
  <assign name="SERIAL_BAUD">115200</assign>
  <!-- servo calibration: 1500 us stops a wheel, +/-200 us is full speed -->
  <assign name="SERVO_STOP_US">1500</assign>
  <assign name="SERVO_SPEED_US">200</assign>
  <!-- how long a full-speed pivot takes per degree of turn (630 ms a quarter turn) -->
  <assign name="TURN_MS_PER_DEGREE">7</assign>
  <!-- MQTT limits: at most MQTT_TOPICS subscriptions of MQTT_TOPIC_LIMIT
       characters; MQTT_QUEUE_LIMIT messages received and waiting (the oldest is
       dropped when a new one arrives on a full queue), each at most
       MQTT_PAYLOAD_LIMIT bytes (longer ones are ignored); as many published while
       not connected, kept until the link is up. About 3.3 KB of RAM in all. -->
  <assign name="MQTT_TOPICS">8</assign>
  <assign name="MQTT_TOPIC_LIMIT">64</assign>
  <assign name="MQTT_QUEUE_LIMIT">8</assign>
  <assign name="MQTT_PAYLOAD_LIMIT">128</assign>
  <!-- reconnecting: the first broker attempt after a failure or a loss waits
       MQTT_RETRY_MS, each further failure doubles the wait up to MQTT_MAX_RETRY_MS;
       one attempt blocks the loop for at most about MQTT_CONNECT_TIMEOUT_MS (TCP)
       plus MQTT_SOCKET_TIMEOUT_S (the broker's answer) -->
  <assign name="MQTT_RETRY_MS">1000</assign>
  <assign name="MQTT_MAX_RETRY_MS">30000</assign>
  <assign name="MQTT_CONNECT_TIMEOUT_MS">2000</assign>
  <assign name="MQTT_SOCKET_TIMEOUT_S">2</assign>
  <!-- the broker drops a robot it has not heard from for 1.5 times this: keep
       single movements shorter, or call StartConnection() between them -->
  <assign name="MQTT_KEEPALIVE_S">15</assign>
</robot-configuration>
