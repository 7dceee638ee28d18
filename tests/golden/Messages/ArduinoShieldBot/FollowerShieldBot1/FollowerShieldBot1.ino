// generated from Messages.commonlang by colc 0.1.0 for (ArduinoShieldBot, ShieldBot1) -- do not edit
#include <Arduino.h>
// CommonLang ints wrap around in 32 bits on every robot: signed overflow must not be
// undefined. colc's own builds pass -fwrapv for the whole image (COLC_WRAPV); any
// other build (the Arduino IDE) gets it here, for this sketch's code.
#ifndef COLC_WRAPV
#pragma GCC optimize ("wrapv")
#endif

// Robot configuration ShieldBot1
const int32_t LEFT_SERVO_PIN = 13;
const int32_t RIGHT_SERVO_PIN = 12;
const int32_t LEFT_WHISKER_PIN = 7;
const int32_t RIGHT_WHISKER_PIN = 5;
const int32_t LEFT_IR_LED_PIN = 9;
const int32_t LEFT_IR_RECEIVER_PIN = 10;
const int32_t RIGHT_IR_LED_PIN = 2;
const int32_t RIGHT_IR_RECEIVER_PIN = 3;
const int32_t LED_PIN = 8;
const int32_t IR_FREQUENCY_HZ = 38000;
const int32_t SERIAL_BAUD = 115200;
const int32_t MQTT_TOPICS = 4;
const int32_t MQTT_TOPIC_LIMIT = 31;
const int32_t MQTT_QUEUE_LIMIT = 4;
const int32_t MQTT_PAYLOAD_LIMIT = 32;
const int32_t MQTT_LINE_LIMIT = 96;
const int32_t MQTT_ANSWER_MS = 50;
const int32_t SERVO_STOP_US = 1500;
const int32_t SERVO_SPEED_US = 200;
const int32_t TURN_MS_PER_DEGREE = 7;

void StartConnection();
void Subscribe(String topic);
void Publish(String topic, String message);
bool ReceivedMessage(String message);
void MoveForward(int32_t time);
void TurnRight(int32_t degrees);
void Delay(int32_t time);
void LightOn();
void LightOff();

#line 31 "<colc-library>/ArduinoShieldBot.xml"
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
#line 60 "FollowerShieldBot1.ino"

#line 50 "<colc-library>/ArduinoShieldBot.xml"
// Serial costs flash and RAM, so it starts only in programs that use it.
void serialStart() {
    static bool started = false;
    if (!started) {
        Serial.begin(SERIAL_BAUD);
        started = true;
    }
}
#line 71 "FollowerShieldBot1.ino"

#line 61 "<colc-library>/ArduinoShieldBot.xml"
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
#line 265 "FollowerShieldBot1.ino"

// Ask colc bridge for its state and one incoming message (about once a second while no bridge answers or the bridge has no broker); call it on every loop.
void StartConnection() {
#line 381 "<colc-library>/ArduinoShieldBot.xml"
    serialStart();
    // A poll costs about 2 ms of serial time: none is spent while nothing can arrive.
    if ((bridgeAnswering && bridgeUp) || millis() - bridgePolledAt >= 1000) {
        bridgePoll();
    }
#line 275 "FollowerShieldBot1.ino"
}

// Receive the messages published on topic (at most MQTT_TOPICS topics of MQTT_TOPIC_LIMIT characters).
void Subscribe(String topic) {
#line 393 "<colc-library>/ArduinoShieldBot.xml"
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
#line 297 "FollowerShieldBot1.ino"
}

// Publish message on topic through colc bridge (which keeps it while the broker is away).
void Publish(String topic, String message) {
#line 417 "<colc-library>/ArduinoShieldBot.xml"
    serialStart();
    bridgeSend(F("pub"), topic.c_str(), message.c_str());
#line 305 "FollowerShieldBot1.ino"
}

// True when message has arrived on a subscribed topic; takes exactly one such message from the queue.
bool ReceivedMessage(String message) {
#line 426 "<colc-library>/ArduinoShieldBot.xml"
    for (uint8_t i = 0; i < bridgeQueued; i++) {
        if (message == bridgeQueue[i]) {
            memmove(bridgeQueue[i], bridgeQueue[i + 1], (bridgeQueued - i - 1) * sizeof bridgeQueue[0]);
            bridgeQueued--;
            return true;
        }
    }
    return false;
#line 319 "FollowerShieldBot1.ino"
}

// Drive forward for time milliseconds.
void MoveForward(int32_t time) {
#line 329 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US + SERVO_SPEED_US, SERVO_STOP_US - SERVO_SPEED_US, time);
#line 326 "FollowerShieldBot1.ino"
}

// Pivot right (clockwise) on the spot by about degrees degrees.
void TurnRight(int32_t degrees) {
#line 347 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US + SERVO_SPEED_US, SERVO_STOP_US + SERVO_SPEED_US, degrees * TURN_MS_PER_DEGREE);
#line 333 "FollowerShieldBot1.ino"
}

// Wait time milliseconds without driving the servos.
void Delay(int32_t time) {
#line 359 "<colc-library>/ArduinoShieldBot.xml"
    delay(time);
#line 340 "FollowerShieldBot1.ino"
}

// Switch the LED on.
void LightOn() {
#line 365 "<colc-library>/ArduinoShieldBot.xml"
    pinMode(LED_PIN, OUTPUT);
    digitalWrite(LED_PIN, HIGH);
#line 348 "FollowerShieldBot1.ino"
}

// Switch the LED off.
void LightOff() {
#line 373 "<colc-library>/ArduinoShieldBot.xml"
    pinMode(LED_PIN, OUTPUT);
    digitalWrite(LED_PIN, LOW);
#line 356 "FollowerShieldBot1.ino"
}

void setup() {
#line 16 "<colc-library>/ArduinoShieldBot.xml"
    pinMode(LEFT_WHISKER_PIN, INPUT);
    pinMode(RIGHT_WHISKER_PIN, INPUT);
    pinMode(LEFT_SERVO_PIN, OUTPUT);
    pinMode(RIGHT_SERVO_PIN, OUTPUT);
#line 365 "FollowerShieldBot1.ino"
    StartConnection();
    Subscribe("fleet/follower");
}

void loop() {
    StartConnection();
    if (ReceivedMessage("go")) {
        MoveForward(500);
        LightOn();
        Publish("fleet/coordinator", "done");
    }
    if (ReceivedMessage("TurnRight")) {
        TurnRight(90);
        LightOff();
        Publish("fleet/coordinator", "done");
    }
    Delay(20);
}
