// generated from BumpCounter.commonlang by colc 0.1.0 for (ArduinoShieldBot, ShieldBot1) -- do not edit
#include <Arduino.h>
// CommonLang ints wrap around in 32 bits on every robot: signed overflow must not be
// undefined. colc's own builds pass -fwrapv for the whole image (COLC_WRAPV); any
// other build (the Arduino IDE) gets it here, for this sketch's code.
#ifndef COLC_WRAPV
#pragma GCC optimize ("wrapv")
#endif

// A string argument made of pieces (literals in flash, numbers, strings), printed
// piece by piece: building an Arduino String would need the heap. A metamethod that
// only prints its string parameter takes the pieces (a ColcJoin of them, or one
// alone) and prints them with colcPrint/colcPrintln, each with the output's own
// print(), so no virtual call stands between them. The pieces live until the call
// they are passed to returns.
template <typename A, typename B>
struct ColcJoin {
    const A &a;
    const B &b;
};

template <typename A, typename B>
ColcJoin<A, B> colcJoin(const A &a, const B &b) {
    return ColcJoin<A, B>{a, b};
}

template <typename Out, typename A>
size_t colcPrint(Out &out, const A &piece) {
    return out.print(piece);
}

template <typename Out, typename A, typename B>
size_t colcPrint(Out &out, const ColcJoin<A, B> &text) {
    size_t printed = colcPrint(out, text.a);       // (the order of + is C++'s choice)
    return printed + colcPrint(out, text.b);
}

template <typename Out, typename A>
size_t colcPrintln(Out &out, const A &text) {
    size_t printed = colcPrint(out, text);
    return printed + out.println();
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
void TurnRight(int32_t degrees);
void Idle(int32_t time);
void Delay(int32_t time);
void LightOn();
void LightOff();
template <typename ColcText0>
void Log(const ColcText0 &text);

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
#line 96 "BumpCounterShieldBot1.ino"

#line 81 "<colc-library>/ArduinoShieldBot.xml"
// Wait ms milliseconds from the call, serving meanwhile; counted down a
// millisecond at a time from the low 16 bits of micros(), like driveFor. The
// last millisecond is not served, so that a step (tens of microseconds) never
// runs past the end: a loop of short waits keeps its time instead of falling
// behind by a step a pass (docs/runtime.md).
void waitFor(int32_t ms) {
    uint16_t start = micros();
    while (ms > 0) {
        if ((uint16_t)((uint16_t)micros() - start) >= 1000) {
            start += 1000;
            ms--;
        } else if (ms > 1) {
            colcService();
        }
    }
}
#line 115 "BumpCounterShieldBot1.ino"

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
#line 191 "BumpCounterShieldBot1.ino"

#line 189 "<colc-library>/ArduinoShieldBot.xml"
    // Serial output that never stalls the robot, interrupt-driven: Log and the
    // bridge's lines are copied into this ring, and the UART's "data register
    // empty" interrupt sends them from it a byte at a time (87 us a byte at
    // 115200 baud) while the program goes on. So printing costs the program the
    // copying only. The ring takes no global RAM: it lies in the RAM the program
    // leaves free, below the SERIAL_STACK_KEEP bytes kept for the stack, and is
    // at most SERIAL_OUT_LIMIT bytes (a program whose globals leave less has a
    // smaller ring; one that leaves less than 16 bytes none, and its bytes go out
    // one by one, waiting). A program with a heap (Strings) has the heap's end
    // set below the ring. A line goes out whole or not at all: the interrupt
    // sends only whole lines, and a line that does not fit is dropped whole and
    // its bytes counted; the first time the ring has room again one line says how
    // many were lost (reported once: a log that floods the line would otherwise
    // flood it with reports). colc's own UART code replaces the core's Serial,
    // whose two 64-byte buffers and class cost 157 bytes of RAM and about 1 KB of
    // flash (docs/runtime.md).
#define COLC_SERIAL_RING
    const uint16_t SERIAL_STACK_KEEP = 768;
    char *serialOutRing = 0;
    uint16_t serialOutSize = 0;             // 0: no ring
    volatile uint16_t serialOutHead = 0;    // the next byte the interrupt sends (its own)
    uint16_t serialOutTail = 0;             // where the next byte goes
    volatile uint16_t serialOutLines = 0;   // the end of the whole lines: the interrupt stops there
    uint32_t serialDropped = 0;             // bytes of lines that did not fit
    bool serialDropSaid = false;

    extern char __heap_start;               // where the globals end
#pragma weak __malloc_heap_end
    extern char *__malloc_heap_end;         // weak: there only in a program with a heap

    // Where the ring goes: below the stack's share, above the globals.
    void serialRingPlace() {
        char *top = (char *)RAMEND + 1 - SERIAL_STACK_KEEP;
        uint16_t room = top > &__heap_start ? top - &__heap_start : 0;
        serialOutSize = room < SERIAL_OUT_LIMIT ? room : SERIAL_OUT_LIMIT;
        if (serialOutSize < 16) {
            serialOutSize = 0;
            return;
        }
        serialOutRing = top - serialOutSize;
        if (&__malloc_heap_end) {
            __malloc_heap_end = serialOutRing;
        }
    }

#ifdef COLC_SERIAL_RECEIVED
    ISR(USART_RX_vect) {
        COLC_SERIAL_RECEIVED(UDR0);
    }
#endif

    ISR(USART_UDRE_vect) {
        uint16_t head = serialOutHead;
        UDR0 = serialOutRing[head];
        if (++head == serialOutSize) {
            head = 0;
        }
        serialOutHead = head;
        if (head == serialOutLines) {
            UCSR0B &= ~_BV(UDRIE0);         // sent all there is
        }
    }

    // Bytes in the ring, sent or not yet (the interrupt moves the head).
    uint16_t serialHeld() {
        cli();
        uint16_t head = serialOutHead;
        sei();
        return serialOutTail >= head ? serialOutTail - head : serialOutTail + serialOutSize - head;
    }

    bool serialRoom(uint16_t bytes) {
        return serialOutSize - 1 - serialHeld() >= bytes;   // (one place stays empty)
    }

    // The lines so far are handed to the interrupt (which, started on an empty
    // ring, would send it all around).
    void serialSend() {
        cli();
        serialOutLines = serialOutTail;
        if (serialOutHead != serialOutTail) {
            UCSR0B |= _BV(UDRIE0);
        }
        sei();
    }

    // One byte in, when there is room (false when not); a newline sends its line.
    // (Without a ring the byte goes out at once, waiting for the UART.)
    bool serialAdd(char c) {
        if (!serialOutSize) {
            while (!(UCSR0A & _BV(UDRE0))) {
            }
            UDR0 = c;
            return true;
        }
        uint16_t next = serialOutTail + 1 == serialOutSize ? 0 : serialOutTail + 1;
        cli();
        bool full = next == serialOutHead;
        sei();
        if (full) {
            return false;
        }
        serialOutRing[serialOutTail] = c;
        serialOutTail = next;
        if (c == '\n') {
            serialSend();
        }
        return true;
    }

    // (the bridge checks its line's room first)
    void serialPut(char c) {
        serialAdd(c);
    }

    // The bytes of the line under way taken back (it did not fit; none was sent).
    void serialTakeBack(uint16_t bytes) {
        serialOutTail = serialOutTail >= bytes ? serialOutTail - bytes
                                               : serialOutTail + serialOutSize - bytes;
    }

    void serialPutText(const char *text) {
        while (*text) {
            serialPut(*text++);
        }
    }

    // Text kept in flash (F("...")): the Uno's RAM is the scarcer.
    void serialPutText(const __FlashStringHelper *text) {
        const char *at = (const char *)text;
        for (char c = pgm_read_byte(at); c; c = pgm_read_byte(++at)) {
            serialPut(c);
        }
    }

    void serialDrain();             // (serialStart's helper has it)

    // Everything held, out now (before a fault halts the board).
    void serialFlush() {
        if (serialOutSize) {
            serialSend();                   // a line cut short goes too
            while (serialHeld()) {
            }
        }
        while (!(UCSR0A & _BV(UDRE0))) {
        }
    }
#line 341 "BumpCounterShieldBot1.ino"

#line 339 "<colc-library>/ArduinoShieldBot.xml"
    // Log's printer: `serialOut.println(text)` prints the pieces of a concatenation
    // one after the other (no String is built, backends/cpp/printable.py), and a
    // line goes into the ring whole or not at all: when a byte does not fit, the
    // bytes of its line so far are taken back (the interrupt sends only whole
    // lines, so they are all still there) and the rest of the line is skipped.
    // A fault prints its report with it too (COLC_FAULT_OUT).
#define COLC_FAULT_OUT serialOut
    class SerialRing : public Print {
    public:
        using Print::write;
        size_t write(uint8_t c) {
            if (skipping) {
                serialDropped++;
                skipping = c != '\n';
            } else if (serialAdd(c)) {
                length = c == '\n' ? 0 : length + 1;
            } else {
                serialTakeBack(length);
                serialDropped += length + 1;
                length = 0;
                skipping = c != '\n';
            }
            return 1;
        }
        // A number's digits, a string: when they fit, one check for the room and
        // one copy (printing costs the program the copying only).
        size_t write(const uint8_t *bytes, size_t size) {
            if (skipping || !serialOutSize || !serialRoom(size)) {
                for (size_t i = 0; i < size; i++) {
                    SerialRing::write(bytes[i]);
                }
                return size;
            }
            bool line = false;
            for (size_t i = 0; i < size; i++) {
                serialOutRing[serialOutTail] = bytes[i];
                if (++serialOutTail == serialOutSize) {
                    serialOutTail = 0;
                }
                line |= bytes[i] == '\n';
                length = bytes[i] == '\n' ? 0 : length + 1;
            }
            if (line) {
                serialSend();
            }
            return size;
        }
        void flush() {
            serialFlush();
        }
    private:
        uint16_t length = 0;        // bytes of the line under way
        bool skipping = false;      // the rest of a line that did not fit
    };
    SerialRing serialOut;
#line 399 "BumpCounterShieldBot1.ino"

#line 397 "<colc-library>/ArduinoShieldBot.xml"
    // The service's step: once after a loss, at the first wait point with room,
    // one line says how many bytes were dropped until then. (In a program that
    // logs, through Log's printer: its number printing is there already.)
    void serialDrain() {
        if (serialDropped && !serialDropSaid && serialRoom(64)) {
            serialDropSaid = true;
#ifdef COLC_FAULT_OUT
            COLC_FAULT_OUT.print(F("colc: serial output too fast: dropped "));
            COLC_FAULT_OUT.print(serialDropped);
            COLC_FAULT_OUT.print(F(" bytes\r\n"));
#else
            char digits[11];
            uint8_t at = sizeof digits - 1;
            digits[at] = '\0';
            for (uint32_t n = serialDropped; n; n /= 10) {
                digits[--at] = '0' + n % 10;
            }
            serialPutText(F("colc: serial output too fast: dropped "));
            serialPutText(digits + at);
            serialPutText(F(" bytes\r\n"));
#endif
        }
    }

    // The serial line costs flash and RAM, so it starts only in programs that use
    // it: 8 data bits, no parity, 1 stop bit, at SERIAL_BAUD (the baud divisor as
    // the Arduino core's Serial.begin() computes it, double speed where it can).
    void serialStart() {
        static bool started = false;
        if (!started) {
            started = true;
            serialRingPlace();
            uint16_t divisor = (F_CPU / 4 / SERIAL_BAUD - 1) / 2;
            bool doubled = !((F_CPU == 16000000UL && SERIAL_BAUD == 57600) || divisor > 4095);
            if (!doubled) {
                divisor = (F_CPU / 8 / SERIAL_BAUD - 1) / 2;
            }
            UCSR0A = doubled ? _BV(U2X0) : 0;
            UBRR0 = divisor;
            UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);
            UCSR0B |= _BV(TXEN0);
            if (!colcServiceStep) {
                colcServiceStep = serialDrain;
            }
        }
    }
#line 448 "BumpCounterShieldBot1.ino"

#line 1037 "<colc-library>/ArduinoShieldBot.xml"
// A whisker closes its switch to ground when it touches something.
bool pressed(uint8_t pin) {
    return digitalRead(pin) == LOW;
}
#line 455 "BumpCounterShieldBot1.ino"

// Nothing to do on this robot: the whiskers are read when Touching*() asks.
void ReadSensors() {
#line 1058 "<colc-library>/ArduinoShieldBot.xml"

#line 461 "BumpCounterShieldBot1.ino"
}

// True when either whisker is pressed.
bool Touching() {
#line 1063 "<colc-library>/ArduinoShieldBot.xml"
    return pressed(LEFT_WHISKER_PIN) || pressed(RIGHT_WHISKER_PIN);
#line 468 "BumpCounterShieldBot1.ino"
}

// Drive forward for time milliseconds.
void MoveForward(int32_t time) {
#line 1111 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US + SERVO_SPEED_US, SERVO_STOP_US - SERVO_SPEED_US, time);
#line 475 "BumpCounterShieldBot1.ino"
}

// Drive backward for time milliseconds.
void MoveBackward(int32_t time) {
#line 1117 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US - SERVO_SPEED_US, SERVO_STOP_US + SERVO_SPEED_US, time);
#line 482 "BumpCounterShieldBot1.ino"
}

// Pivot left (counter-clockwise) on the spot by about degrees degrees.
void TurnLeft(int32_t degrees) {
#line 1123 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US - SERVO_SPEED_US, SERVO_STOP_US - SERVO_SPEED_US, degrees * TURN_MS_PER_DEGREE);
#line 489 "BumpCounterShieldBot1.ino"
}

// Pivot right (clockwise) on the spot by about degrees degrees.
void TurnRight(int32_t degrees) {
#line 1129 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US + SERVO_SPEED_US, SERVO_STOP_US + SERVO_SPEED_US, degrees * TURN_MS_PER_DEGREE);
#line 496 "BumpCounterShieldBot1.ino"
}

// Stand still, wheels held at stop, for time milliseconds.
void Idle(int32_t time) {
#line 1135 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US, SERVO_STOP_US, time);
#line 503 "BumpCounterShieldBot1.ino"
}

// Wait time milliseconds without driving the servos.
void Delay(int32_t time) {
#line 1142 "<colc-library>/ArduinoShieldBot.xml"
    waitFor(time);
#line 510 "BumpCounterShieldBot1.ino"
}

// Switch the LED on.
void LightOn() {
#line 1149 "<colc-library>/ArduinoShieldBot.xml"
    pinMode(LED_PIN, OUTPUT);
    digitalWrite(LED_PIN, HIGH);
#line 518 "BumpCounterShieldBot1.ino"
}

// Switch the LED off.
void LightOff() {
#line 1157 "<colc-library>/ArduinoShieldBot.xml"
    pinMode(LED_PIN, OUTPUT);
    digitalWrite(LED_PIN, LOW);
#line 526 "BumpCounterShieldBot1.ino"
}

// Send a line of text over the USB serial port (SERIAL_BAUD baud).
template <typename ColcText0>
void Log(const ColcText0 &text) {
#line 1218 "<colc-library>/ArduinoShieldBot.xml"
    serialStart();
    colcPrintln(serialOut, text);
#line 535 "BumpCounterShieldBot1.ino"
}

// Script BumpCounter
int32_t bumps = 0;
bool turnLeftNext = true;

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
#line 554 "BumpCounterShieldBot1.ino"
    LightOn();
    Delay(200);
    LightOff();
    Log(F("ready"));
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
        Log(colcJoin(F("bumps: "), bumps));
        if (bumps % 5 == 0) {
            Idle(2000);
        }
    } else {
        MoveForward(100);
    }
}
