// generated from OriginalForms.commonlang by colc 0.1.0 for (ArduinoShieldBot, ShieldBot1) -- do not edit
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
const int32_t MQTT_LINE_LIMIT = 108;
const int32_t MQTT_ANSWER_MS = 50;
const int32_t SERVO_STOP_US = 1500;
const int32_t SERVO_SPEED_US = 200;
const int32_t TURN_MS_PER_DEGREE = 7;

void Idle(int32_t time);
void blink(int32_t times);

#line 55 "<colc-library>/ArduinoShieldBot.xml"
// One pulse to each servo, both at once, so that the pair takes only as long as
// its longer pulse. Each pulse ends by micros(): on the Uno, delayMicroseconds
// counts cycles, so every interrupt it spans (Serial, millis()) would lengthen
// the pulse.
void servoPulses(uint16_t leftUs, uint16_t rightUs) {
    bool leftHigh = true, rightHigh = true;
    uint32_t rise = micros();
    digitalWrite(LEFT_SERVO_PIN, HIGH);
    digitalWrite(RIGHT_SERVO_PIN, HIGH);
    while (leftHigh || rightHigh) {
        uint32_t high = micros() - rise;
        if (leftHigh && high >= leftUs) {
            digitalWrite(LEFT_SERVO_PIN, LOW);
            leftHigh = false;
        }
        if (rightHigh && high >= rightUs) {
            digitalWrite(RIGHT_SERVO_PIN, LOW);
            rightHigh = false;
        }
    }
}

// Hold both wheels at the given pulse widths (microseconds) for ms milliseconds,
// counted from the call: it returns ms after it started, whatever servo frames
// that spans (LANGUAGE.md section 8). A servo keeps the speed of its last pulse
// until the next one, which it wants about every 20 ms: a pulse pair goes out at
// once when the widths change and then every 20 ms, across calls too (a loop of
// short drives keeps the servos' 20 ms frame), and a drive that ends between two
// pulses just returns, its last frame cut short. A pair that would not end before
// the deadline is not sent, so a drive shorter than its longer pulse (under 2 ms)
// leaves the wheels as they were. Times are differences of micros(), right
// across its wrap every 71 minutes (a longer drive is counted a minute at a
// time, and millis() tells a last pulse that old from a recent one).
void driveFor(uint16_t leftUs, uint16_t rightUs, int32_t ms) {
    static uint32_t pulsedUs, pulsedMs;           // when the last pair started
    static uint16_t pulsedLeft, pulsedRight;      // its widths (0: none yet)
    uint32_t start = micros();
    uint32_t pairUs = (leftUs > rightUs ? leftUs : rightUs) + 40;   // + the pin writes
    while (ms > 0) {
        int32_t part = ms < 60000 ? ms : 60000;
        ms -= part;
        uint32_t partUs = (uint32_t)part * 1000;
        for (;;) {
            uint32_t now = micros();
            uint32_t done = now - start;
            if (done >= partUs) {
                break;
            }
            bool same = leftUs == pulsedLeft && rightUs == pulsedRight &&
                        millis() - pulsedMs < 1000;
            uint32_t since = now - pulsedUs;
            if ((!same || since >= 20000) && partUs - done >= pairUs) {
                // on the 20 ms grid of the pulses before, unless a frame was missed
                pulsedUs = same && since < 40000 ? pulsedUs + 20000 : now;
                pulsedMs = millis();
                pulsedLeft = leftUs;
                pulsedRight = rightUs;
                servoPulses(leftUs, rightUs);
            }
        }
        start += partUs;
    }
}
#line 100 "StandbyShieldBot1.ino"

// Stand still, wheels held at stop, for time milliseconds.
void Idle(int32_t time) {
#line 536 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US, SERVO_STOP_US, time);
#line 106 "StandbyShieldBot1.ino"
}

void setup() {
#line 40 "<colc-library>/ArduinoShieldBot.xml"
    pinMode(LEFT_WHISKER_PIN, INPUT);
    pinMode(RIGHT_WHISKER_PIN, INPUT);
    pinMode(LEFT_SERVO_PIN, OUTPUT);
    pinMode(RIGHT_SERVO_PIN, OUTPUT);
#line 115 "StandbyShieldBot1.ino"
}

void loop() {
    // the script has no loop(): after its setup the robot idles (LANGUAGE.md §1)
}

void blink(int32_t times) {
    Idle(times);
}
