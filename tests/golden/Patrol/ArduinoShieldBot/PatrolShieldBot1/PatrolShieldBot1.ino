// generated from Patrol.commonlang by colc 0.1.0 for (ArduinoShieldBot, ShieldBot1) -- do not edit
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
#line 25 "PatrolShieldBot1.ino"

void ReadSensors();
bool Touching();
bool Seeing();
void MoveForward(int32_t time);
void MoveBackward(int32_t time);
void TurnLeft(int32_t degrees);
void TurnRight(int32_t degrees);
bool zigzag(int32_t legs, int32_t legTime);
int32_t turnFor(int32_t leg);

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
#line 51 "PatrolShieldBot1.ino"

#line 45 "<colc-library>/ArduinoShieldBot.xml"
// Pivot time for an angle, from the configuration's calibration.
int32_t turnTime(int32_t degrees) {
    return degrees * TURN_MS_PER_90_DEGREES / 90;
}
#line 58 "PatrolShieldBot1.ino"

#line 52 "<colc-library>/ArduinoShieldBot.xml"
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
#line 71 "PatrolShieldBot1.ino"

// Read both whiskers; Touching*() report what was read here.
void ReadSensors() {
#line 67 "<colc-library>/ArduinoShieldBot.xml"
    whiskerLeft = digitalRead(LEFT_WHISKER_PIN) == LOW;
    whiskerRight = digitalRead(RIGHT_WHISKER_PIN) == LOW;
#line 78 "PatrolShieldBot1.ino"
}

// True when either whisker was pressed at the last ReadSensors().
bool Touching() {
#line 74 "<colc-library>/ArduinoShieldBot.xml"
    return whiskerLeft || whiskerRight;
#line 85 "PatrolShieldBot1.ino"
}

// True when either IR detector sees an object now.
bool Seeing() {
#line 95 "<colc-library>/ArduinoShieldBot.xml"
    return irDetect(LEFT_IR_LED_PIN, LEFT_IR_RECEIVER_PIN) ||
           irDetect(RIGHT_IR_LED_PIN, RIGHT_IR_RECEIVER_PIN);
#line 93 "PatrolShieldBot1.ino"
}

// Drive forward for time milliseconds.
void MoveForward(int32_t time) {
#line 122 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US + SERVO_SPEED_US, SERVO_STOP_US - SERVO_SPEED_US, time);
#line 100 "PatrolShieldBot1.ino"
}

// Drive backward for time milliseconds.
void MoveBackward(int32_t time) {
#line 128 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US - SERVO_SPEED_US, SERVO_STOP_US + SERVO_SPEED_US, time);
#line 107 "PatrolShieldBot1.ino"
}

// Pivot left (counter-clockwise) on the spot by about degrees degrees.
void TurnLeft(int32_t degrees) {
#line 134 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US - SERVO_SPEED_US, SERVO_STOP_US - SERVO_SPEED_US, turnTime(degrees));
#line 114 "PatrolShieldBot1.ino"
}

// Pivot right (clockwise) on the spot by about degrees degrees.
void TurnRight(int32_t degrees) {
#line 140 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US + SERVO_SPEED_US, SERVO_STOP_US + SERVO_SPEED_US, turnTime(degrees));
#line 121 "PatrolShieldBot1.ino"
}

// Script Patrol
int32_t side = 0;

void setup() {
#line 22 "<colc-library>/ArduinoShieldBot.xml"
    pinMode(LEFT_WHISKER_PIN, INPUT);
    pinMode(RIGHT_WHISKER_PIN, INPUT);
    pinMode(LEFT_SERVO_PIN, OUTPUT);
    pinMode(RIGHT_SERVO_PIN, OUTPUT);
#line 133 "PatrolShieldBot1.ino"
}

void loop() {
    if (zigzag(4, 250)) {
        TurnRight(90);
        side = (side + 1) % 4;
    } else {
        MoveBackward(400);
        TurnLeft(135);
    }
}

bool zigzag(int32_t legs, int32_t legTime) {
    for (int32_t leg = 0; leg < legs; leg++) {
        ReadSensors();
        if (Touching() || Seeing()) {
            return false;
        }
        MoveForward(legTime);
        if (leg % 2 == 0) {
            TurnLeft(turnFor(leg));
        } else {
            TurnRight(turnFor(leg));
        }
    }
    return true;
}

int32_t turnFor(int32_t leg) {
    int32_t angle = 10 + leg * 5;
    if (angle > 30) {
        angle = 30;
    }
    return angle;
}
