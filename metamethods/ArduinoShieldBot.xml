<?xml version="1.0" encoding="UTF-8"?>
<!--
  Parallax BOE Shield-Bot on an Arduino Uno.

  Two continuous-rotation servos drive the wheels. Debian packages no Servo
  library, and this robot needs none: the helper driveFor() sends the servo
  pulses itself (a pulse of STOP +/- SPEED microseconds to each servo every
  20 ms), which also keeps the sketch small and its timing visible in a
  simulator. Every configuration of this kind must assign the pins and
  calibration constants named below.
-->
<robot-kind name="ArduinoShieldBot" target="arduino" board="uno">
  <doc>Parallax BOE Shield-Bot: two continuous-rotation servos, two whiskers, two IR detectors, an LED</doc>

  <globals><![CDATA[
    // Whisker state as of the last ReadSensors() (true = pressed).
    bool whiskerLeft = false;
    bool whiskerRight = false;
  ]]></globals>

  <setup><![CDATA[
    pinMode(LEFT_WHISKER_PIN, INPUT);
    pinMode(RIGHT_WHISKER_PIN, INPUT);
    pinMode(LEFT_SERVO_PIN, OUTPUT);
    pinMode(RIGHT_SERVO_PIN, OUTPUT);
  ]]></setup>

  <helper name="driveFor"><![CDATA[
    // Hold both wheels at the given pulse widths (microseconds) for ms milliseconds:
    // one 20 ms frame is a pulse to each servo followed by the rest of the frame.
    void driveFor(int32_t leftUs, int32_t rightUs, int32_t ms) {
        for (int32_t elapsed = 0; elapsed < ms; elapsed += 20) {
            digitalWrite(LEFT_SERVO_PIN, HIGH);
            delayMicroseconds(leftUs);
            digitalWrite(LEFT_SERVO_PIN, LOW);
            digitalWrite(RIGHT_SERVO_PIN, HIGH);
            delayMicroseconds(rightUs);
            digitalWrite(RIGHT_SERVO_PIN, LOW);
            delay(20 - (leftUs + rightUs) / 1000);
        }
    }
  ]]></helper>

  <helper name="turnTime"><![CDATA[
    // Pivot time for an angle, from the configuration's calibration.
    int32_t turnTime(int32_t degrees) {
        return degrees * TURN_MS_PER_90_DEGREES / 90;
    }
  ]]></helper>

  <helper name="irDetect"><![CDATA[
    // An IR detector sees an object when the 38 kHz light of its LED comes back.
    bool irDetect(uint8_t ledPin, uint8_t receiverPin) {
        pinMode(ledPin, OUTPUT);
        pinMode(receiverPin, INPUT);
        tone(ledPin, IR_FREQUENCY_HZ, 8);
        delay(1);
        bool seen = digitalRead(receiverPin) == LOW;
        delay(1);
        return seen;
    }
  ]]></helper>

  <metamethod name="ReadSensors">
    <doc>Read both whiskers; Touching*() report what was read here.</doc>
    <body><![CDATA[
      whiskerLeft = digitalRead(LEFT_WHISKER_PIN) == LOW;
      whiskerRight = digitalRead(RIGHT_WHISKER_PIN) == LOW;
    ]]></body>
  </metamethod>

  <metamethod name="Touching" returns="boolean">
    <doc>True when either whisker was pressed at the last ReadSensors().</doc>
    <body>return whiskerLeft || whiskerRight;</body>
  </metamethod>

  <metamethod name="TouchingBoth" returns="boolean">
    <doc>True when both whiskers were pressed at the last ReadSensors().</doc>
    <body>return whiskerLeft &amp;&amp; whiskerRight;</body>
  </metamethod>

  <metamethod name="TouchingLeft" returns="boolean">
    <doc>True when the left whisker was pressed at the last ReadSensors().</doc>
    <body>return whiskerLeft;</body>
  </metamethod>

  <metamethod name="TouchingRight" returns="boolean">
    <doc>True when the right whisker was pressed at the last ReadSensors().</doc>
    <body>return whiskerRight;</body>
  </metamethod>

  <metamethod name="Seeing" returns="boolean">
    <doc>True when either IR detector sees an object now.</doc>
    <body><![CDATA[
      return irDetect(LEFT_IR_LED_PIN, LEFT_IR_RECEIVER_PIN) ||
             irDetect(RIGHT_IR_LED_PIN, RIGHT_IR_RECEIVER_PIN);
    ]]></body>
  </metamethod>

  <metamethod name="SeeingBoth" returns="boolean">
    <doc>True when both IR detectors see an object now.</doc>
    <body><![CDATA[
      bool left = irDetect(LEFT_IR_LED_PIN, LEFT_IR_RECEIVER_PIN);
      bool right = irDetect(RIGHT_IR_LED_PIN, RIGHT_IR_RECEIVER_PIN);
      return left && right;
    ]]></body>
  </metamethod>

  <metamethod name="SeeingLeft" returns="boolean">
    <doc>True when the left IR detector sees an object now.</doc>
    <body>return irDetect(LEFT_IR_LED_PIN, LEFT_IR_RECEIVER_PIN);</body>
  </metamethod>

  <metamethod name="SeeingRight" returns="boolean">
    <doc>True when the right IR detector sees an object now.</doc>
    <body>return irDetect(RIGHT_IR_LED_PIN, RIGHT_IR_RECEIVER_PIN);</body>
  </metamethod>

  <metamethod name="MoveForward">
    <doc>Drive forward for time milliseconds.</doc>
    <param name="time" type="int"/>
    <body>driveFor(SERVO_STOP_US + SERVO_SPEED_US, SERVO_STOP_US - SERVO_SPEED_US, time);</body>
  </metamethod>

  <metamethod name="MoveBackward">
    <doc>Drive backward for time milliseconds.</doc>
    <param name="time" type="int"/>
    <body>driveFor(SERVO_STOP_US - SERVO_SPEED_US, SERVO_STOP_US + SERVO_SPEED_US, time);</body>
  </metamethod>

  <metamethod name="TurnLeft">
    <doc>Pivot left (counter-clockwise) on the spot by about degrees degrees.</doc>
    <param name="degrees" type="int"/>
    <body>driveFor(SERVO_STOP_US - SERVO_SPEED_US, SERVO_STOP_US - SERVO_SPEED_US, turnTime(degrees));</body>
  </metamethod>

  <metamethod name="TurnRight">
    <doc>Pivot right (clockwise) on the spot by about degrees degrees.</doc>
    <param name="degrees" type="int"/>
    <body>driveFor(SERVO_STOP_US + SERVO_SPEED_US, SERVO_STOP_US + SERVO_SPEED_US, turnTime(degrees));</body>
  </metamethod>

  <metamethod name="Idle">
    <doc>Stand still, wheels held at stop, for time milliseconds.</doc>
    <param name="time" type="int"/>
    <body>driveFor(SERVO_STOP_US, SERVO_STOP_US, time);</body>
  </metamethod>

  <metamethod name="Delay">
    <doc>Wait time milliseconds without driving the servos.</doc>
    <param name="time" type="int"/>
    <body>delay(time);</body>
  </metamethod>

  <metamethod name="LightOn">
    <doc>Switch the LED on.</doc>
    <body><![CDATA[
      pinMode(LED_PIN, OUTPUT);
      digitalWrite(LED_PIN, HIGH);
    ]]></body>
  </metamethod>

  <metamethod name="LightOff">
    <doc>Switch the LED off.</doc>
    <body><![CDATA[
      pinMode(LED_PIN, OUTPUT);
      digitalWrite(LED_PIN, LOW);
    ]]></body>
  </metamethod>

  <metamethod name="Log">
    <doc>Send a line of text over the USB serial port (9600 baud).</doc>
    <param name="text" type="string"/>
    <body><![CDATA[
      // Serial costs flash and RAM, so it starts only in programs that log.
      static bool serialStarted = false;
      if (!serialStarted) {
          Serial.begin(9600);
          serialStarted = true;
      }
      Serial.println(text);
    ]]></body>
  </metamethod>
</robot-kind>
