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
const int32_t MQTT_LINE_LIMIT = 108;
const int32_t MQTT_ANSWER_MS = 50;
const int32_t MQTT_POLL_MS = 20;
const int32_t SERIAL_OUT_LIMIT = 384;
const int32_t SERVO_STOP_US = 1500;
const int32_t SERVO_SPEED_US = 200;
const int32_t TURN_MS_PER_DEGREE = 7;

void ReadSensors();
bool Touching();
void MoveForward(int32_t time);
void MoveBackward(int32_t time);
void TurnLeft(int32_t degrees);

#line 65 "<colc-library>/ArduinoShieldBot.xml"
// colc's service layer (docs/runtime.md): what must go on while the robot
// drives -- the serial output, the bridge's polls and answers -- is one
// function that every wait point calls: driveFor's loop (every drive, Idle),
// waitFor (Delay), StartConnection. It stays a null pointer, and costs
// nothing, in a program that neither logs nor talks: serialStart() and
// StartConnection() set it.
void (*colcServiceStep)() = 0;

inline void colcService() {
    if (colcServiceStep) {
        colcServiceStep();
    }
}
#line 55 "MyScriptShieldBot1.ino"

#line 100 "<colc-library>/ArduinoShieldBot.xml"
// Timer1 is the servo frame's clock, as it is the Servo library's: setup() makes
// it count 20 ms frames over and over (4 us a tick on the Uno), so TCNT1 is the
// time into the frame and TOV1 says a frame has ended since the last pulse pair.
// OCR1A and OCR1B, whose compare units nothing uses, keep that pair's widths.
// That is all a drive remembers from the one before, and it takes no RAM.
const uint16_t SERVO_US_PER_TICK = 64 / (F_CPU / 1000000L);
const uint16_t SERVO_FRAME_TICKS = 20000 / SERVO_US_PER_TICK;

// One pulse to each servo, both at once (widths in Timer1 ticks), so that the
// pair takes only as long as its longer pulse. It goes out on the frames of the
// pairs before when it is the next of theirs and less than 5 ms late; otherwise
// it starts a new frame.
__attribute__((noinline)) void servoPulses(uint16_t left, uint16_t right, bool next) {
    uint16_t rise = TCNT1;
    if (!next || rise >= SERVO_FRAME_TICKS / 4) {
        TCNT1 = rise = 0;
    }
    OCR1A = left;
    OCR1B = right;
    TIFR1 = _BV(TOV1);                  // a flag clears by writing 1
    digitalWrite(LEFT_SERVO_PIN, HIGH);
    digitalWrite(RIGHT_SERVO_PIN, HIGH);
    uint8_t high = 3;                   // bit 0: left, bit 1: right
    while (high) {
        uint16_t width = TCNT1 - rise;
        if (TIFR1 & _BV(TOV1)) {        // a pulse longer than its frame ends with it
            width = 0xFFFF;
        }
        if ((high & 1) && width >= left) {
            digitalWrite(LEFT_SERVO_PIN, LOW);
            high &= ~1;
        }
        if ((high & 2) && width >= right) {
            digitalWrite(RIGHT_SERVO_PIN, LOW);
            high &= ~2;
        }
    }
}

// Hold both wheels at the given pulse widths (microseconds) for ms milliseconds,
// counted from the call: it returns ms after it started, whatever servo frames
// that spans (docs/language.md#time). A servo keeps the speed of its last pulse
// until the next one, which it wants about every 20 ms: a pulse pair goes out at
// once when the widths change and then every 20 ms, across calls too (a loop of
// short drives keeps the servos' 20 ms frame), and a drive that ends between two
// pulses just returns, its last frame cut short. A pair that would not end before
// the deadline is not sent, so a drive shorter than its longer pulse (under 2 ms)
// leaves the wheels as they were. The time is counted down a millisecond at a
// time from the low 16 bits of micros(), so no product overflows and no wrap
// matters.
void driveFor(uint16_t leftUs, uint16_t rightUs, int32_t ms) {
    uint16_t left = leftUs / SERVO_US_PER_TICK, right = rightUs / SERVO_US_PER_TICK;
    uint16_t pairUs = (leftUs > rightUs ? leftUs : rightUs) + 40;   // + the pin writes
    // (16 bits of micros() are enough: nothing in the loop takes 65 ms)
    uint16_t start = micros();                  // of the millisecond under way
    while (ms > 0) {
        uint16_t done = (uint16_t)micros() - start;
        if (done >= 1000) {
            start += 1000;
            ms--;
            continue;
        }
        bool same = OCR1A == left && OCR1B == right;
        // (a pair lasts under 65 ms: a drive with more left has time for it, and
        // the microseconds left of a shorter one fit 16 bits)
        if ((!same || (TIFR1 & _BV(TOV1))) &&
            (ms > 65 || (uint16_t)ms * 1000u - done >= pairUs)) {
            servoPulses(left, right, same);
        } else if (ms > 1) {
            colcService();      // between pulses only, and not in the last millisecond
        }
    }
}
#line 131 "MyScriptShieldBot1.ino"

#line 1224 "<colc-library>/ArduinoShieldBot.xml"
// A whisker closes its switch to ground when it touches something.
bool pressed(uint8_t pin) {
    return digitalRead(pin) == LOW;
}
#line 138 "MyScriptShieldBot1.ino"

// Nothing to do on this robot: the whiskers are read when Touching*() asks.
void ReadSensors() {
#line 1245 "<colc-library>/ArduinoShieldBot.xml"

#line 144 "MyScriptShieldBot1.ino"
}

// True when either whisker is pressed.
bool Touching() {
#line 1250 "<colc-library>/ArduinoShieldBot.xml"
    return pressed(LEFT_WHISKER_PIN) || pressed(RIGHT_WHISKER_PIN);
#line 151 "MyScriptShieldBot1.ino"
}

// Drive forward for time milliseconds.
void MoveForward(int32_t time) {
#line 1298 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US + SERVO_SPEED_US, SERVO_STOP_US - SERVO_SPEED_US, time);
#line 158 "MyScriptShieldBot1.ino"
}

// Drive backward for time milliseconds.
void MoveBackward(int32_t time) {
#line 1304 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US - SERVO_SPEED_US, SERVO_STOP_US + SERVO_SPEED_US, time);
#line 165 "MyScriptShieldBot1.ino"
}

// Pivot left (counter-clockwise) on the spot by about degrees degrees.
void TurnLeft(int32_t degrees) {
#line 1310 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US - SERVO_SPEED_US, SERVO_STOP_US - SERVO_SPEED_US, degrees * TURN_MS_PER_DEGREE);
#line 172 "MyScriptShieldBot1.ino"
}

void setup() {
#line 42 "<colc-library>/ArduinoShieldBot.xml"
    pinMode(LEFT_WHISKER_PIN, INPUT);
    pinMode(RIGHT_WHISKER_PIN, INPUT);
    pinMode(LEFT_SERVO_PIN, OUTPUT);
    pinMode(RIGHT_SERVO_PIN, OUTPUT);
    // Timer1 counts driveFor's 20 ms servo frames: fast PWM mode up to ICR1 (its
    // outputs off), 64 cycles a tick; the core's init() left it in 8-bit PWM mode
    // for analogWrite on pins 9 and 10
    ICR1 = 20000 / (64 / (F_CPU / 1000000L)) - 1;
    TCCR1A = _BV(WGM11);
    TCCR1B = _BV(WGM13) | _BV(WGM12) | _BV(CS11) | _BV(CS10);
#line 187 "MyScriptShieldBot1.ino"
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
