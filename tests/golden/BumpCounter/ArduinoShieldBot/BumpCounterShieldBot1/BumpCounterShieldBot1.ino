// generated from BumpCounter.commonlang by colc 0.1.0 for (ArduinoShieldBot, ShieldBot1) -- do not edit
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
void TurnRight(int32_t degrees);
void Idle(int32_t time);
void Delay(int32_t time);
void LightOn();
void LightOff();
void Log(String text);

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
#line 62 "BumpCounterShieldBot1.ino"

#line 50 "<colc-library>/ArduinoShieldBot.xml"
// Serial costs flash and RAM, so it starts only in programs that use it.
void serialStart() {
    static bool started = false;
    if (!started) {
        Serial.begin(SERIAL_BAUD);
        started = true;
    }
}
#line 73 "BumpCounterShieldBot1.ino"

#line 255 "<colc-library>/ArduinoShieldBot.xml"
// A whisker closes its switch to ground when it touches something.
bool pressed(uint8_t pin) {
    return digitalRead(pin) == LOW;
}
#line 80 "BumpCounterShieldBot1.ino"

// Nothing to do on this robot: the whiskers are read when Touching*() asks.
void ReadSensors() {
#line 276 "<colc-library>/ArduinoShieldBot.xml"

#line 86 "BumpCounterShieldBot1.ino"
}

// True when either whisker is pressed.
bool Touching() {
#line 281 "<colc-library>/ArduinoShieldBot.xml"
    return pressed(LEFT_WHISKER_PIN) || pressed(RIGHT_WHISKER_PIN);
#line 93 "BumpCounterShieldBot1.ino"
}

// Drive forward for time milliseconds.
void MoveForward(int32_t time) {
#line 329 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US + SERVO_SPEED_US, SERVO_STOP_US - SERVO_SPEED_US, time);
#line 100 "BumpCounterShieldBot1.ino"
}

// Drive backward for time milliseconds.
void MoveBackward(int32_t time) {
#line 335 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US - SERVO_SPEED_US, SERVO_STOP_US + SERVO_SPEED_US, time);
#line 107 "BumpCounterShieldBot1.ino"
}

// Pivot left (counter-clockwise) on the spot by about degrees degrees.
void TurnLeft(int32_t degrees) {
#line 341 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US - SERVO_SPEED_US, SERVO_STOP_US - SERVO_SPEED_US, degrees * TURN_MS_PER_DEGREE);
#line 114 "BumpCounterShieldBot1.ino"
}

// Pivot right (clockwise) on the spot by about degrees degrees.
void TurnRight(int32_t degrees) {
#line 347 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US + SERVO_SPEED_US, SERVO_STOP_US + SERVO_SPEED_US, degrees * TURN_MS_PER_DEGREE);
#line 121 "BumpCounterShieldBot1.ino"
}

// Stand still, wheels held at stop, for time milliseconds.
void Idle(int32_t time) {
#line 353 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US, SERVO_STOP_US, time);
#line 128 "BumpCounterShieldBot1.ino"
}

// Wait time milliseconds without driving the servos.
void Delay(int32_t time) {
#line 359 "<colc-library>/ArduinoShieldBot.xml"
    delay(time);
#line 135 "BumpCounterShieldBot1.ino"
}

// Switch the LED on.
void LightOn() {
#line 365 "<colc-library>/ArduinoShieldBot.xml"
    pinMode(LED_PIN, OUTPUT);
    digitalWrite(LED_PIN, HIGH);
#line 143 "BumpCounterShieldBot1.ino"
}

// Switch the LED off.
void LightOff() {
#line 373 "<colc-library>/ArduinoShieldBot.xml"
    pinMode(LED_PIN, OUTPUT);
    digitalWrite(LED_PIN, LOW);
#line 151 "BumpCounterShieldBot1.ino"
}

// Send a line of text over the USB serial port (SERIAL_BAUD baud).
void Log(String text) {
#line 441 "<colc-library>/ArduinoShieldBot.xml"
    serialStart();
    Serial.println(text);
#line 159 "BumpCounterShieldBot1.ino"
}

// Script BumpCounter
int32_t bumps = 0;
bool turnLeftNext = true;

void setup() {
#line 16 "<colc-library>/ArduinoShieldBot.xml"
    pinMode(LEFT_WHISKER_PIN, INPUT);
    pinMode(RIGHT_WHISKER_PIN, INPUT);
    pinMode(LEFT_SERVO_PIN, OUTPUT);
    pinMode(RIGHT_SERVO_PIN, OUTPUT);
#line 172 "BumpCounterShieldBot1.ino"
    LightOn();
    Delay(200);
    LightOff();
    Log("ready");
}

void loop() {
    ReadSensors();
    if (Touching()) {
        bumps++;
        MoveBackward(300);
        if (turnLeftNext) {
            TurnLeft(90);
        } else {
            TurnRight(90);
        }
        turnLeftNext = !turnLeftNext;
        Log(String("bumps: ") + bumps);
        if (bumps % 5 == 0) {
            Idle(2000);
        }
    } else {
        MoveForward(100);
    }
}
