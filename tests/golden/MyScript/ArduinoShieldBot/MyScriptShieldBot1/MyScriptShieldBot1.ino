// generated from MyScript.commonlang by colc 0.1.0 for (ArduinoShieldBot, ShieldBot1) -- do not edit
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
const int32_t SERVO_STOP_US = 1500;
const int32_t SERVO_SPEED_US = 200;
const int32_t TURN_MS_PER_90_DEGREES = 600;

// Robot kind ArduinoShieldBot
#line 16 "<colc-library>/ArduinoShieldBot.xml"
// Whisker state as of the last ReadSensors() (true = pressed).
bool whiskerLeft = false;
bool whiskerRight = false;
#line 25 "MyScriptShieldBot1.ino"

void ReadSensors();
bool Touching();
void MoveForward(int32_t time);
void MoveBackward(int32_t time);
void TurnLeft(int32_t degrees);

#line 29 "<colc-library>/ArduinoShieldBot.xml"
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
#line 47 "MyScriptShieldBot1.ino"

#line 45 "<colc-library>/ArduinoShieldBot.xml"
// Pivot time for an angle, from the configuration's calibration.
int32_t turnTime(int32_t degrees) {
    return degrees * TURN_MS_PER_90_DEGREES / 90;
}
#line 54 "MyScriptShieldBot1.ino"

// Read both whiskers; Touching*() report what was read here.
void ReadSensors() {
#line 67 "<colc-library>/ArduinoShieldBot.xml"
    whiskerLeft = digitalRead(LEFT_WHISKER_PIN) == LOW;
    whiskerRight = digitalRead(RIGHT_WHISKER_PIN) == LOW;
#line 61 "MyScriptShieldBot1.ino"
}

// True when either whisker was pressed at the last ReadSensors().
bool Touching() {
#line 74 "<colc-library>/ArduinoShieldBot.xml"
    return whiskerLeft || whiskerRight;
#line 68 "MyScriptShieldBot1.ino"
}

// Drive forward for time milliseconds.
void MoveForward(int32_t time) {
#line 122 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US + SERVO_SPEED_US, SERVO_STOP_US - SERVO_SPEED_US, time);
#line 75 "MyScriptShieldBot1.ino"
}

// Drive backward for time milliseconds.
void MoveBackward(int32_t time) {
#line 128 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US - SERVO_SPEED_US, SERVO_STOP_US + SERVO_SPEED_US, time);
#line 82 "MyScriptShieldBot1.ino"
}

// Pivot left (counter-clockwise) on the spot by about degrees degrees.
void TurnLeft(int32_t degrees) {
#line 134 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US - SERVO_SPEED_US, SERVO_STOP_US - SERVO_SPEED_US, turnTime(degrees));
#line 89 "MyScriptShieldBot1.ino"
}

void setup() {
#line 22 "<colc-library>/ArduinoShieldBot.xml"
    pinMode(LEFT_WHISKER_PIN, INPUT);
    pinMode(RIGHT_WHISKER_PIN, INPUT);
    pinMode(LEFT_SERVO_PIN, OUTPUT);
    pinMode(RIGHT_SERVO_PIN, OUTPUT);
#line 98 "MyScriptShieldBot1.ino"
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
