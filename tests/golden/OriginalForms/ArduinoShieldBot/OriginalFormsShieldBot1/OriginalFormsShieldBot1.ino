// generated from OriginalForms.commonlang by colc 0.1.0 for (ArduinoShieldBot, ShieldBot1) -- do not edit
#include <Arduino.h>
// CommonLang ints wrap around in 32 bits on every robot: signed overflow must not be
// undefined. colc's own builds pass -fwrapv for the whole image (COLC_WRAPV); any
// other build (the Arduino IDE) gets it here, for this sketch's code.
#ifndef COLC_WRAPV
#pragma GCC optimize ("wrapv")
#endif

// A string argument made of pieces (literals in flash, numbers, strings), printed
// piece by piece: building an Arduino String would need the heap. The pieces live
// until the call they are passed to returns.
template <typename A, typename B>
class ColcJoin : public Printable {
public:
    ColcJoin(const A &a, const B &b) : a(a), b(b) {}
    size_t printTo(Print &out) const {
        return out.print(a) + out.print(b);
    }
private:
    const A &a;
    const B &b;
};

template <typename A, typename B>
ColcJoin<A, B> colcJoin(const A &a, const B &b) {
    return ColcJoin<A, B>(a, b);
}

template <typename A>
class ColcText : public Printable {
public:
    explicit ColcText(const A &a) : a(a) {}
    size_t printTo(Print &out) const {
        return out.print(a);
    }
private:
    const A &a;
};

template <typename A>
ColcText<A> colcText(const A &a) {
    return ColcText<A>(a);
}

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

void ReadSensors();
bool Touching();
bool TouchingBoth();
bool TouchingLeft();
bool Seeing();
bool SeeingBoth();
bool SeeingLeft();
bool SeeingRight();
void MoveForward(int32_t time);
void MoveBackward(int32_t time);
void TurnLeft(int32_t degrees);
void TurnRight(int32_t degrees);
void Idle(int32_t time);
void Delay(int32_t time);
void Log(const Printable &text);
int32_t report(int32_t round_, int32_t step);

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
#line 150 "OriginalFormsShieldBot1.ino"

#line 121 "<colc-library>/ArduinoShieldBot.xml"
// Serial costs flash and RAM, so it starts only in programs that use it.
void serialStart() {
    static bool started = false;
    if (!started) {
        Serial.begin(SERIAL_BAUD);
        started = true;
    }
}
#line 161 "OriginalFormsShieldBot1.ino"

#line 438 "<colc-library>/ArduinoShieldBot.xml"
// A whisker closes its switch to ground when it touches something.
bool pressed(uint8_t pin) {
    return digitalRead(pin) == LOW;
}
#line 168 "OriginalFormsShieldBot1.ino"

#line 445 "<colc-library>/ArduinoShieldBot.xml"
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
#line 181 "OriginalFormsShieldBot1.ino"

// Nothing to do on this robot: the whiskers are read when Touching*() asks.
void ReadSensors() {
#line 459 "<colc-library>/ArduinoShieldBot.xml"

#line 187 "OriginalFormsShieldBot1.ino"
}

// True when either whisker is pressed.
bool Touching() {
#line 464 "<colc-library>/ArduinoShieldBot.xml"
    return pressed(LEFT_WHISKER_PIN) || pressed(RIGHT_WHISKER_PIN);
#line 194 "OriginalFormsShieldBot1.ino"
}

// True when both whiskers are pressed.
bool TouchingBoth() {
#line 469 "<colc-library>/ArduinoShieldBot.xml"
    return pressed(LEFT_WHISKER_PIN) && pressed(RIGHT_WHISKER_PIN);
#line 201 "OriginalFormsShieldBot1.ino"
}

// True when the left whisker is pressed.
bool TouchingLeft() {
#line 474 "<colc-library>/ArduinoShieldBot.xml"
    return pressed(LEFT_WHISKER_PIN);
#line 208 "OriginalFormsShieldBot1.ino"
}

// True when either IR detector sees an object now.
bool Seeing() {
#line 485 "<colc-library>/ArduinoShieldBot.xml"
    return irDetect(LEFT_IR_LED_PIN, LEFT_IR_RECEIVER_PIN) ||
           irDetect(RIGHT_IR_LED_PIN, RIGHT_IR_RECEIVER_PIN);
#line 216 "OriginalFormsShieldBot1.ino"
}

// True when both IR detectors see an object now.
bool SeeingBoth() {
#line 493 "<colc-library>/ArduinoShieldBot.xml"
    bool left = irDetect(LEFT_IR_LED_PIN, LEFT_IR_RECEIVER_PIN);
    bool right = irDetect(RIGHT_IR_LED_PIN, RIGHT_IR_RECEIVER_PIN);
    return left && right;
#line 225 "OriginalFormsShieldBot1.ino"
}

// True when the left IR detector sees an object now.
bool SeeingLeft() {
#line 501 "<colc-library>/ArduinoShieldBot.xml"
    return irDetect(LEFT_IR_LED_PIN, LEFT_IR_RECEIVER_PIN);
#line 232 "OriginalFormsShieldBot1.ino"
}

// True when the right IR detector sees an object now.
bool SeeingRight() {
#line 506 "<colc-library>/ArduinoShieldBot.xml"
    return irDetect(RIGHT_IR_LED_PIN, RIGHT_IR_RECEIVER_PIN);
#line 239 "OriginalFormsShieldBot1.ino"
}

// Drive forward for time milliseconds.
void MoveForward(int32_t time) {
#line 512 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US + SERVO_SPEED_US, SERVO_STOP_US - SERVO_SPEED_US, time);
#line 246 "OriginalFormsShieldBot1.ino"
}

// Drive backward for time milliseconds.
void MoveBackward(int32_t time) {
#line 518 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US - SERVO_SPEED_US, SERVO_STOP_US + SERVO_SPEED_US, time);
#line 253 "OriginalFormsShieldBot1.ino"
}

// Pivot left (counter-clockwise) on the spot by about degrees degrees.
void TurnLeft(int32_t degrees) {
#line 524 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US - SERVO_SPEED_US, SERVO_STOP_US - SERVO_SPEED_US, degrees * TURN_MS_PER_DEGREE);
#line 260 "OriginalFormsShieldBot1.ino"
}

// Pivot right (clockwise) on the spot by about degrees degrees.
void TurnRight(int32_t degrees) {
#line 530 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US + SERVO_SPEED_US, SERVO_STOP_US + SERVO_SPEED_US, degrees * TURN_MS_PER_DEGREE);
#line 267 "OriginalFormsShieldBot1.ino"
}

// Stand still, wheels held at stop, for time milliseconds.
void Idle(int32_t time) {
#line 536 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US, SERVO_STOP_US, time);
#line 274 "OriginalFormsShieldBot1.ino"
}

// Wait time milliseconds without driving the servos.
void Delay(int32_t time) {
#line 543 "<colc-library>/ArduinoShieldBot.xml"
    if (time > 0) {
        delay(time);
    }
#line 283 "OriginalFormsShieldBot1.ino"
}

// Send a line of text over the USB serial port (SERIAL_BAUD baud).
void Log(const Printable &text) {
#line 628 "<colc-library>/ArduinoShieldBot.xml"
    serialStart();
    Serial.println(text);
#line 291 "OriginalFormsShieldBot1.ino"
}

void setup() {
#line 40 "<colc-library>/ArduinoShieldBot.xml"
    pinMode(LEFT_WHISKER_PIN, INPUT);
    pinMode(RIGHT_WHISKER_PIN, INPUT);
    pinMode(LEFT_SERVO_PIN, OUTPUT);
    pinMode(RIGHT_SERVO_PIN, OUTPUT);
#line 300 "OriginalFormsShieldBot1.ino"
}

void loop() {
    ReadSensors();
    Log(colcText(F("single quotes, \"double\" ones inside")));
    Log(colcText(F("escapes: ' \" \\ \t \r\n \b \f été 🤖")));
    if (Touching()) {
        MoveBackward(300);
    } else {
        while (TouchingLeft()) {
            TurnRight(45);
            ReadSensors();
        }
    }
    if (!(SeeingLeft() || SeeingRight())) {
        MoveForward(100);
    } else {
        for (int32_t i = 0; i < 2; i++) {
            TurnLeft(report(i, 10));
        }
    }
    if (Seeing()) {
        Idle(10);
    } else {
        Idle(1);
    }
    if (TouchingBoth()) {
        Delay(5);
    } else if (SeeingBoth()) {
        Delay(6);
    } else {
        Delay(7);
    }
}

int32_t report(int32_t round_, int32_t step) {
    int32_t value = round_ * step;
    if (round_ == 0) {
        value = 5;
    } else {
        value++;
    }
    Log(colcJoin(F("round "), colcJoin(round_, colcJoin(F(": "), value))));
    if (value > 100) {
        return 100;
    } else {
        return value;
    }
}
