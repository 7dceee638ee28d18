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

  <setup><![CDATA[
    pinMode(LEFT_WHISKER_PIN, INPUT);
    pinMode(RIGHT_WHISKER_PIN, INPUT);
    pinMode(LEFT_SERVO_PIN, OUTPUT);
    pinMode(RIGHT_SERVO_PIN, OUTPUT);
  ]]></setup>

  <!-- a fault (LANGUAGE.md §4): stop the wheels and open the serial line, on which
       colc then reports it -->
  <fault><![CDATA[
    digitalWrite(LEFT_SERVO_PIN, LOW);    // no more pulses: the servos stop
    digitalWrite(RIGHT_SERVO_PIN, LOW);
    serialStart();
  ]]></fault>

  <helper name="driveFor"><![CDATA[
    // Hold both wheels at the given pulse widths (microseconds) for ms milliseconds,
    // one 20 ms servo frame at a time: a pulse to each servo, then the rest of the
    // frame (measured with micros(): delayMicroseconds is exact only to 16383 us).
    void driveFor(uint16_t leftUs, uint16_t rightUs, int32_t ms) {
        for (int32_t elapsed = 0; elapsed < ms; elapsed += 20) {
            uint16_t frameStart = micros();
            digitalWrite(LEFT_SERVO_PIN, HIGH);
            delayMicroseconds(leftUs);
            digitalWrite(LEFT_SERVO_PIN, LOW);
            digitalWrite(RIGHT_SERVO_PIN, HIGH);
            delayMicroseconds(rightUs);
            digitalWrite(RIGHT_SERVO_PIN, LOW);
            while ((uint16_t)((uint16_t)micros() - frameStart) < 20000) {
            }
        }
    }
  ]]></helper>

  <helper name="serialStart"><![CDATA[
    // Serial costs flash and RAM, so it starts only in programs that use it.
    void serialStart() {
        static bool started = false;
        if (!started) {
            Serial.begin(SERIAL_BAUD);
            started = true;
        }
    }
  ]]></helper>

  <helper name="bridge"><![CDATA[
    // Messaging through `colc bridge`, which relays between this serial line and an
    // MQTT broker (docs/mqtt.md describes the line protocol). The board asks for
    // one message at a time ("@mqtt poll") and reads the answer at once, so no
    // more than one line is ever in flight: the Uno's serial input buffer holds
    // only 64 bytes while a metamethod like MoveForward blocks. Buffers are
    // fixed: the Uno has 2 KB of RAM. Lines that do not start with "@mqtt " are
    // not for the board; the bridge shows the board's own (Log) as its output.
    char bridgeTopics[MQTT_TOPICS][MQTT_TOPIC_LIMIT + 1];
    uint8_t bridgeTopicCount = 0;
    char bridgeQueue[MQTT_QUEUE_LIMIT][MQTT_PAYLOAD_LIMIT + 1];
    uint8_t bridgeQueued = 0;
    char bridgeLine[MQTT_LINE_LIMIT + 1];
    uint8_t bridgeLineLength = 0;
    bool bridgeOverflow = false;
    bool bridgeUp = false;          // the bridge answers and has a broker
    bool bridgeAnswering = false;   // the bridge answered the last poll
    uint32_t bridgePolledAt = 0;

    // '\\', newline and CR are escaped everywhere, a space also in topics (it ends the field).
    void bridgeWriteEscaped(const char *text, bool topic) {
        for (; *text; text++) {
            char c = *text;
            if (c == '\\') {
                Serial.print(F("\\\\"));
            } else if (c == '\n') {
                Serial.print(F("\\n"));
            } else if (c == '\r') {
                Serial.print(F("\\r"));
            } else if (c == ' ' && topic) {
                Serial.print(F("\\s"));
            } else {
                Serial.write(c);
            }
        }
    }

    void bridgeSend(const __FlashStringHelper *verb, const char *topic, const char *payload) {
        Serial.print(F("@mqtt "));
        Serial.print(verb);
        if (topic) {
            Serial.write(' ');
            bridgeWriteEscaped(topic, true);
        }
        if (payload) {
            Serial.write(' ');
            bridgeWriteEscaped(payload, false);
        }
        Serial.write('\n');
    }

    // Undo the escapes in place; false for a malformed field.
    bool bridgeUnescape(char *text) {
        char *out = text;
        for (char *in = text; *in; in++) {
            if (*in != '\\') {
                *out++ = *in;
                continue;
            }
            in++;
            if (*in == '\\') {
                *out++ = '\\';
            } else if (*in == 'n') {
                *out++ = '\n';
            } else if (*in == 'r') {
                *out++ = '\r';
            } else if (*in == 's') {
                *out++ = ' ';
            } else {
                return false;
            }
        }
        *out = '\0';
        return true;
    }

    // MQTT topic matching: '+' is one level, '#' the rest ("a/#" also matches "a").
    bool bridgeMatches(const char *filter, const char *topic) {
        while (*filter) {
            if (*filter == '#') {
                return true;
            }
            if (*filter == '+') {
                while (*topic && *topic != '/') {
                    topic++;
                }
                filter++;
                continue;
            }
            if (*filter != *topic) {
                return filter[0] == '/' && filter[1] == '#' && !*topic;
            }
            filter++;
            topic++;
        }
        return !*topic;
    }

    // A message for a topic the board did not subscribe to is ignored.
    bool bridgeWants(const char *topic) {
        for (uint8_t i = 0; i < bridgeTopicCount; i++) {
            if (bridgeMatches(bridgeTopics[i], topic)) {
                return true;
            }
        }
        return false;
    }

    void bridgeEnqueue(const char *payload) {
        if (strlen(payload) > MQTT_PAYLOAD_LIMIT) {
            return;
        }
        if (bridgeQueued == MQTT_QUEUE_LIMIT) {  // full: the oldest message goes
            memmove(bridgeQueue[0], bridgeQueue[1], sizeof bridgeQueue - sizeof bridgeQueue[0]);
            bridgeQueued--;
        }
        strcpy(bridgeQueue[bridgeQueued++], payload);
    }

    void bridgeSubscribeAll() {
        for (uint8_t i = 0; i < bridgeTopicCount; i++) {
            bridgeSend(F("sub"), bridgeTopics[i], 0);
        }
    }

    // One answer of the bridge: "up" (fresh: send the subscriptions again),
    // "idle", "down" (no broker) or "msg TOPIC PAYLOAD".
    void bridgeHandle(char *line) {
        if (strncmp(line, "@mqtt ", 6) != 0) {
            return;
        }
        char *verb = line + 6;
        bridgeAnswering = true;
        if (strcmp(verb, "up") == 0) {
            bridgeUp = true;
            bridgeSubscribeAll();
        } else if (strcmp(verb, "idle") == 0) {
            bridgeUp = true;
        } else if (strcmp(verb, "down") == 0) {
            bridgeUp = false;
        } else if (strncmp(verb, "msg ", 4) == 0) {
            bridgeUp = true;
            char *topic = verb + 4;
            char *payload = strchr(topic, ' ');
            if (!payload) {
                return;
            }
            *payload++ = '\0';
            if (bridgeUnescape(topic) && bridgeUnescape(payload) && bridgeWants(topic)) {
                bridgeEnqueue(payload);
            }
        }
    }

    // Read what has arrived; true once a whole line was handled.
    bool bridgeRead() {
        while (Serial.available() > 0) {
            char c = Serial.read();
            if (c == '\n') {
                bool complete = !bridgeOverflow;
                if (complete) {
                    bridgeLine[bridgeLineLength] = '\0';
                    bridgeHandle(bridgeLine);
                }
                bridgeLineLength = 0;
                bridgeOverflow = false;
                if (complete) {
                    return true;
                }
            } else if (c != '\r') {
                if (bridgeLineLength < MQTT_LINE_LIMIT) {
                    bridgeLine[bridgeLineLength++] = c;
                } else {
                    bridgeOverflow = true;  // too long for the board: the line is dropped
                }
            }
        }
        return false;
    }

    // Ask the bridge for its state and one message, and wait briefly for the answer.
    void bridgePoll() {
        bridgePolledAt = millis();
        Serial.print(F("@mqtt poll\n"));
        while (millis() - bridgePolledAt < MQTT_ANSWER_MS) {
            if (bridgeRead()) {
                return;
            }
        }
        bridgeAnswering = false;    // no bridge listening: poll again only now and then
        bridgeUp = false;
    }
  ]]></helper>

  <helper name="pressed"><![CDATA[
    // A whisker closes its switch to ground when it touches something.
    bool pressed(uint8_t pin) {
        return digitalRead(pin) == LOW;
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
    <doc>Nothing to do on this robot: the whiskers are read when Touching*() asks.</doc>
    <body></body>
  </metamethod>

  <metamethod name="Touching" returns="boolean">
    <doc>True when either whisker is pressed.</doc>
    <body>return pressed(LEFT_WHISKER_PIN) || pressed(RIGHT_WHISKER_PIN);</body>
  </metamethod>

  <metamethod name="TouchingBoth" returns="boolean">
    <doc>True when both whiskers are pressed.</doc>
    <body>return pressed(LEFT_WHISKER_PIN) &amp;&amp; pressed(RIGHT_WHISKER_PIN);</body>
  </metamethod>

  <metamethod name="TouchingLeft" returns="boolean">
    <doc>True when the left whisker is pressed.</doc>
    <body>return pressed(LEFT_WHISKER_PIN);</body>
  </metamethod>

  <metamethod name="TouchingRight" returns="boolean">
    <doc>True when the right whisker is pressed.</doc>
    <body>return pressed(RIGHT_WHISKER_PIN);</body>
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
    <body>driveFor(SERVO_STOP_US - SERVO_SPEED_US, SERVO_STOP_US - SERVO_SPEED_US, degrees * TURN_MS_PER_DEGREE);</body>
  </metamethod>

  <metamethod name="TurnRight">
    <doc>Pivot right (clockwise) on the spot by about degrees degrees.</doc>
    <param name="degrees" type="int"/>
    <body>driveFor(SERVO_STOP_US + SERVO_SPEED_US, SERVO_STOP_US + SERVO_SPEED_US, degrees * TURN_MS_PER_DEGREE);</body>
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

  <metamethod name="StartConnection">
    <doc>Ask colc bridge for its state and one incoming message (about once a second while no bridge answers or the bridge has no broker); call it on every loop.</doc>
    <body><![CDATA[
      serialStart();
      // A poll costs about 2 ms of serial time: none is spent while nothing can arrive.
      if ((bridgeAnswering && bridgeUp) || millis() - bridgePolledAt >= 1000) {
          bridgePoll();
      }
    ]]></body>
  </metamethod>

  <metamethod name="Subscribe">
    <doc>Receive the messages published on topic (at most MQTT_TOPICS topics of MQTT_TOPIC_LIMIT characters).</doc>
    <param name="topic" type="string"/>
    <body><![CDATA[
      serialStart();
      if (topic.length() > MQTT_TOPIC_LIMIT) {
          return;
      }
      for (uint8_t i = 0; i < bridgeTopicCount; i++) {
          if (topic == bridgeTopics[i]) {
              return;
          }
      }
      if (bridgeTopicCount == MQTT_TOPICS) {
          return;
      }
      strcpy(bridgeTopics[bridgeTopicCount++], topic.c_str());
      if (bridgeUp) {
          bridgeSend(F("sub"), topic.c_str(), 0);
      }
    ]]></body>
  </metamethod>

  <metamethod name="Publish">
    <doc>Publish message on topic through colc bridge (which keeps it while the broker is away).</doc>
    <param name="topic" type="string"/>
    <param name="message" type="string"/>
    <body><![CDATA[
      serialStart();
      bridgeSend(F("pub"), topic.c_str(), message.c_str());
    ]]></body>
  </metamethod>

  <metamethod name="ReceivedMessage" returns="boolean">
    <doc>True when message has arrived on a subscribed topic; takes exactly one such message from the queue.</doc>
    <param name="message" type="string"/>
    <body><![CDATA[
      for (uint8_t i = 0; i < bridgeQueued; i++) {
          if (message == bridgeQueue[i]) {
              memmove(bridgeQueue[i], bridgeQueue[i + 1], (bridgeQueued - i - 1) * sizeof bridgeQueue[0]);
              bridgeQueued--;
              return true;
          }
      }
      return false;
    ]]></body>
  </metamethod>

  <metamethod name="Log">
    <doc>Send a line of text over the USB serial port (SERIAL_BAUD baud).</doc>
    <param name="text" type="string"/>
    <body><![CDATA[
      serialStart();
      Serial.println(text);
    ]]></body>
  </metamethod>

  <!-- colc sim (docs/simulator.md): the whiskers and IR receivers a scenario can
       drive, and the servo pulses that turn the wheels. -->
  <simulation>
    <pin-input name="left_whisker" pin="LEFT_WHISKER_PIN" active="low">
      <shared name="bumper"/>
    </pin-input>
    <pin-input name="right_whisker" pin="RIGHT_WHISKER_PIN" active="low">
      <shared name="bumper"/>
    </pin-input>
    <pin-input name="left_ir" pin="LEFT_IR_RECEIVER_PIN" active="low">
      <shared name="obstacle"/>
    </pin-input>
    <pin-input name="right_ir" pin="RIGHT_IR_RECEIVER_PIN" active="low">
      <shared name="obstacle"/>
    </pin-input>
    <!-- the servos face each other, so the right one runs forward on short pulses -->
    <servo-wheel side="left" pin="LEFT_SERVO_PIN" stop-us="SERVO_STOP_US" full-us="SERVO_SPEED_US" forward="1"/>
    <servo-wheel side="right" pin="RIGHT_SERVO_PIN" stop-us="SERVO_STOP_US" full-us="SERVO_SPEED_US" forward="-1"/>
  </simulation>
</robot-kind>
