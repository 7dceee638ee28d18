// generated from Messages.commonlang by colc 0.1.0 for (ArduinoShieldBot, ShieldBot1) -- do not edit
#include <Arduino.h>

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
const int32_t SERVO_STOP_US = 1500;
const int32_t SERVO_SPEED_US = 200;
const int32_t TURN_MS_PER_DEGREE = 7;

void MoveForward(int32_t time);
void TurnRight(int32_t degrees);
void Delay(int32_t time);
void LightOn();
void LightOff();

#line 23 "<colc-library>/ArduinoShieldBot.xml"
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
#line 44 "FollowerShieldBot1.ino"

// Drive forward for time milliseconds.
void MoveForward(int32_t time) {
#line 127 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US + SERVO_SPEED_US, SERVO_STOP_US - SERVO_SPEED_US, time);
#line 50 "FollowerShieldBot1.ino"
}

// Pivot right (clockwise) on the spot by about degrees degrees.
void TurnRight(int32_t degrees) {
#line 145 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US + SERVO_SPEED_US, SERVO_STOP_US + SERVO_SPEED_US, degrees * TURN_MS_PER_DEGREE);
#line 57 "FollowerShieldBot1.ino"
}

// Wait time milliseconds without driving the servos.
void Delay(int32_t time) {
#line 157 "<colc-library>/ArduinoShieldBot.xml"
    delay(time);
#line 64 "FollowerShieldBot1.ino"
}

// Switch the LED on.
void LightOn() {
#line 163 "<colc-library>/ArduinoShieldBot.xml"
    pinMode(LED_PIN, OUTPUT);
    digitalWrite(LED_PIN, HIGH);
#line 72 "FollowerShieldBot1.ino"
}

// Switch the LED off.
void LightOff() {
#line 171 "<colc-library>/ArduinoShieldBot.xml"
    pinMode(LED_PIN, OUTPUT);
    digitalWrite(LED_PIN, LOW);
#line 80 "FollowerShieldBot1.ino"
}

void setup() {
#line 16 "<colc-library>/ArduinoShieldBot.xml"
    pinMode(LEFT_WHISKER_PIN, INPUT);
    pinMode(RIGHT_WHISKER_PIN, INPUT);
    pinMode(LEFT_SERVO_PIN, OUTPUT);
    pinMode(RIGHT_SERVO_PIN, OUTPUT);
#line 89 "FollowerShieldBot1.ino"
}

void loop() {
    if (false) {
        MoveForward(500);
        LightOn();
    }
    if (false) {
        TurnRight(90);
        LightOff();
    }
    Delay(20);
}
