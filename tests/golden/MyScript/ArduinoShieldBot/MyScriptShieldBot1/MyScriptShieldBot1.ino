// generated from MyScript.commonlang by colc 0.1.0 for (ArduinoShieldBot, ShieldBot1) -- do not edit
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

void ReadSensors();
bool Touching();
void MoveForward(int32_t time);
void MoveBackward(int32_t time);
void TurnLeft(int32_t degrees);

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
#line 56 "MyScriptShieldBot1.ino"

#line 255 "<colc-library>/ArduinoShieldBot.xml"
// A whisker closes its switch to ground when it touches something.
bool pressed(uint8_t pin) {
    return digitalRead(pin) == LOW;
}
#line 63 "MyScriptShieldBot1.ino"

// Nothing to do on this robot: the whiskers are read when Touching*() asks.
void ReadSensors() {
#line 276 "<colc-library>/ArduinoShieldBot.xml"

#line 69 "MyScriptShieldBot1.ino"
}

// True when either whisker is pressed.
bool Touching() {
#line 281 "<colc-library>/ArduinoShieldBot.xml"
    return pressed(LEFT_WHISKER_PIN) || pressed(RIGHT_WHISKER_PIN);
#line 76 "MyScriptShieldBot1.ino"
}

// Drive forward for time milliseconds.
void MoveForward(int32_t time) {
#line 329 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US + SERVO_SPEED_US, SERVO_STOP_US - SERVO_SPEED_US, time);
#line 83 "MyScriptShieldBot1.ino"
}

// Drive backward for time milliseconds.
void MoveBackward(int32_t time) {
#line 335 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US - SERVO_SPEED_US, SERVO_STOP_US + SERVO_SPEED_US, time);
#line 90 "MyScriptShieldBot1.ino"
}

// Pivot left (counter-clockwise) on the spot by about degrees degrees.
void TurnLeft(int32_t degrees) {
#line 341 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US - SERVO_SPEED_US, SERVO_STOP_US - SERVO_SPEED_US, degrees * TURN_MS_PER_DEGREE);
#line 97 "MyScriptShieldBot1.ino"
}

void setup() {
#line 16 "<colc-library>/ArduinoShieldBot.xml"
    pinMode(LEFT_WHISKER_PIN, INPUT);
    pinMode(RIGHT_WHISKER_PIN, INPUT);
    pinMode(LEFT_SERVO_PIN, OUTPUT);
    pinMode(RIGHT_SERVO_PIN, OUTPUT);
#line 106 "MyScriptShieldBot1.ino"
}

void loop() {
    ReadSensors();
    if (Touching()) {
        MoveBackward(500);
        TurnLeft(90);
    } else {
        MoveForward(100);
    }
}
