// generated from OriginalForms.commonlang by colc 0.1.0 for (ArduinoShieldBot, ShieldBot1) -- do not edit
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

void Idle(int32_t time);
void Delay(int32_t time);
template <typename ColcText0>
void Log(const ColcText0 &text);
String describe(String text, bool flag);
int32_t twice(int32_t x);
bool positive(int32_t x);
void stop(int32_t m);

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
#line 92 "EverythingShieldBot1.ino"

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
#line 111 "EverythingShieldBot1.ino"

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
#line 187 "EverythingShieldBot1.ino"

#line 189 "<colc-library>/ArduinoShieldBot.xml"
    // Serial output that never stalls the robot, interrupt-driven: Log and the
    // bridge write their lines into this ring, and the UART's "data register
    // empty" interrupt sends them from it a byte at a time (87 us a byte at
    // 115200 baud) while the program goes on. So printing costs the program the
    // copying only. The ring takes no global RAM: it lies in the RAM the program
    // leaves free, below the SERIAL_STACK_KEEP bytes kept for the stack, and is
    // at most SERIAL_OUT_LIMIT bytes (a program whose globals leave less has a
    // smaller ring; one that leaves less than 16 bytes none, and its bytes go out
    // one by one, waiting). A program with a heap (Strings) has the heap's end
    // set below the ring. A line goes out whole or not at all: it is written past
    // the end of the lines handed to the interrupt (whose end only moves at a
    // newline, so no byte needs the interrupts held off) and handed over at its
    // newline; a writer looks for room first (serialFree()), and one that finds
    // none drops the line whole (Log's printer counts it, serialOut) or does not
    // make it (the bridge). colc's own UART code replaces the core's Serial, whose two
    // 64-byte buffers and class cost 157 bytes of RAM and about 1 KB of flash
    // (docs/runtime.md).
#define COLC_SERIAL_RING
    const uint16_t SERIAL_STACK_KEEP = 768;
    char *serialOutRing = 0;
    uint16_t serialOutSize = 0;             // 0: no ring
    volatile uint16_t serialOutHead = 0;    // the next byte the interrupt sends (its own)
    volatile uint16_t serialOutTail = 0;    // the end of the whole lines: the interrupt stops there
    uint16_t serialLineLength = 0;          // bytes of the line under way, past the tail

    extern char __heap_start;               // where the globals end
#pragma weak __malloc_heap_end
    extern char *__malloc_heap_end;         // weak: there only in a program with a heap
#pragma weak __brkval
    extern char *__brkval;                  // the heap's end so far (malloc's)

    // Where the ring goes: below the stack's share, above the globals -- and in a
    // program with a heap, above what the heap already holds and taking at most
    // half of the room left, so that Strings still find the RAM they found before
    // the ring (a goal's plan line is a String of ~100 bytes: a ring that took all
    // the room made it empty).
    void serialRingPlace() {
        char *top = (char *)RAMEND + 1 - SERIAL_STACK_KEEP;
        char *low = &__heap_start;
        if (&__malloc_heap_end && __brkval > low) {
            low = __brkval;                 // a String made before the first line
        }
        uint16_t room = top > low ? top - low : 0;
        if (&__malloc_heap_end) {
            room /= 2;
        }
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
        if (head == serialOutTail) {
            UCSR0B &= ~_BV(UDRIE0);         // sent all there is
        }
    }

    // The bytes a line can take now: all but those not yet sent (the interrupt
    // moves the head) and the one place that stays empty.
    uint16_t serialFree() {
        cli();
        uint16_t head = serialOutHead;
        sei();
        uint16_t tail = serialOutTail;
        return (head > tail ? head - tail : head + serialOutSize - tail) - 1;
    }

    // The line under way handed to the interrupt.
    void serialLineEnd() {
        uint16_t tail = serialOutTail + serialLineLength;
        if (tail >= serialOutSize) {
            tail -= serialOutSize;
        }
        serialLineLength = 0;
        cli();
        serialOutTail = tail;
        if (tail != serialOutHead) {
            UCSR0B |= _BV(UDRIE0);          // (started on an empty ring it would send it all around)
        }
        sei();
    }

    // One byte of the line under way, which the caller has made sure has room
    // (serialFree()); its newline hands the line over. (Without a ring the byte
    // goes out at once, waiting for the UART.)
    void serialPut(char c) {
        if (!serialOutSize) {
            while (!(UCSR0A & _BV(UDRE0))) {
            }
            UDR0 = c;
            return;
        }
        uint16_t at = serialOutTail + serialLineLength++;
        serialOutRing[at >= serialOutSize ? at - serialOutSize : at] = c;
        if (c == '\n') {
            serialLineEnd();
        }
    }

    // Text kept in flash (F("...")): the Uno's RAM is the scarcer.
    void serialPutText(const __FlashStringHelper *text) {
        const char *at = (const char *)text;
        for (char c = pgm_read_byte(at); c; c = pgm_read_byte(++at)) {
            serialPut(c);
        }
    }

    // Everything held, out now (before a fault halts the board).
    void serialFlush() {
        if (serialOutSize) {
            serialLineEnd();                // a line cut short goes too
            while (serialFree() != serialOutSize - 1) {
            }
        }
        while (!(UCSR0A & _BV(UDRE0))) {
        }
    }
#line 325 "EverythingShieldBot1.ino"

#line 327 "<colc-library>/ArduinoShieldBot.xml"
    // Log's printer: `serialOut.println(text)` prints the pieces of a concatenation
    // one after the other (no String is built, backends/cpp/printable.py) into the
    // line under way, which goes into the ring whole or not at all: when a byte
    // does not fit, the line so far is taken back (none of it was handed over)
    // and the rest of it only counted. The room is looked up again only when the
    // room last seen is used up. A fault prints its report with it too
    // (COLC_FAULT_OUT). Once after a loss, at the first wait point with room, one
    // line says how many bytes were dropped until then (drain(), the service's
    // step). (The bridge's lines are the protocol's: it checks their room itself
    // and makes good those it could not send, docs/runtime.md.)
    //
    // It prints texts and numbers itself, as the core's Print does (decimal,
    // CR LF after a line), without being a Print: a Print's virtual write(), its
    // table and constructor cost about 150 bytes of flash in every program that
    // logs. Any other piece (a String, a double) goes through a Print made for
    // it (SerialPrinter), so only a program that prints one pays for that.
#define COLC_FAULT_OUT serialOut
    class SerialRing {
    public:
        size_t write(uint8_t c) {
            if (!lost) {
                if (serialLineLength == room) {
                    room = serialFree();        // (without a ring, 0xFFFF: no byte is lost)
                }
                lost = serialLineLength >= room;
            }
            if (!lost) {
                serialPut(c);
            } else if (serialLineLength++, c == '\n') {
                dropped += serialLineLength;
                serialLineLength = 0;
                lost = false;
            }
            if (c == '\n') {
                room = 0;               // (other lines may come before the next)
            }
            return 1;
        }
        size_t print(const __FlashStringHelper *text) {
            size_t printed = 0;
            for (const char *at = (const char *)text; char c = pgm_read_byte(at); at++) {
                printed += write(c);
            }
            return printed;
        }
        size_t print(const char *text) {
            size_t printed = 0;
            while (*text) {
                printed += write(*text++);
            }
            return printed;
        }
        size_t print(char c) {
            return write(c);
        }
        // A String (every Log text of a traced build, which --compare times): when
        // it fits and holds no line end, one look for room and a plain copy. A byte
        // at a time with a look each (or through the Print below, a virtual call a
        // byte) made a traced build's 20 start-up lines 1.4 ms late. Only programs
        // that print a String have it.
        size_t print(const String &text) {
            uint16_t size = text.length();
            if (!lost && serialLineLength + size > room) {
                room = serialFree();
            }
            if (!serialOutSize || lost || serialLineLength + size > room ||
                    memchr(text.c_str(), '\n', size)) {       // (then a byte at a time)
                return print(text.c_str());
            }
            uint16_t at = serialOutTail + serialLineLength;     // (serialPut's place)
            if (at >= serialOutSize) {
                at -= serialOutSize;
            }
            for (const char *c = text.c_str(); *c; c++) {
                serialOutRing[at] = *c;
                if (++at == serialOutSize) {
                    at = 0;
                }
            }
            serialLineLength += size;
            return size;
        }
        size_t print(unsigned long n) {
            char digits[11];
            // (avr-libc's ultoa: the ltoa that made texts use is linked already, and
            // a digit loop here would bring a 32-bit division of its own)
            return print((const char *)ultoa(n, digits, 10));   // (a char * would pick the template below)
        }
        size_t print(long n) {
            if (n >= 0) {
                return print((unsigned long)n);
            }
            write('-');
            return 1 + print(0UL - (unsigned long)n);
        }
        size_t print(int n) {
            return print((long)n);
        }
        size_t print(unsigned int n) {
            return print((unsigned long)n);
        }
        size_t print(unsigned char n) {
            return print((unsigned long)n);
        }
        template <typename Other>
        size_t print(const Other &other);       // (below: through a Print)
        size_t println() {
            write('\r');
            return 1 + write('\n');
        }
        template <typename Piece>
        size_t println(const Piece &piece) {
            size_t printed = print(piece);
            return printed + println();
        }
        void flush() {
            serialFlush();
        }
        void drain() {
            if (dropped && !dropSaid && serialFree() >= 64) {
                dropSaid = true;
                print(F("colc: serial output too fast: dropped "));
                print(dropped);
                print(F(" bytes\r\n"));
            }
        }
    private:
        uint16_t room = 0;          // for the line under way, when last looked at
        bool lost = false;          // the line under way did not fit: only counted
        uint32_t dropped = 0;       // bytes of the lines that did not fit
        bool dropSaid = false;
    };
    SerialRing serialOut;

    // The core's Print for the pieces SerialRing does not print itself.
    class SerialPrinter : public Print {
    public:
        using Print::write;
        size_t write(uint8_t c) {
            return serialOut.write(c);
        }
    };

    template <typename Other>
    size_t SerialRing::print(const Other &other) {
        SerialPrinter printer;
        return printer.print(other);
    }

#define COLC_SERIAL_DRAIN serialDrain
    void serialDrain() {
        serialOut.drain();
    }
#line 481 "EverythingShieldBot1.ino"

#line 483 "<colc-library>/ArduinoShieldBot.xml"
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
#ifdef COLC_SERIAL_DRAIN
            if (!colcServiceStep) {
                colcServiceStep = COLC_SERIAL_DRAIN;
            }
#endif
        }
    }
#line 508 "EverythingShieldBot1.ino"

// Stand still, wheels held at stop, for time milliseconds.
void Idle(int32_t time) {
#line 1322 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US, SERVO_STOP_US, time);
#line 514 "EverythingShieldBot1.ino"
}

// Wait time milliseconds without driving the servos.
void Delay(int32_t time) {
#line 1329 "<colc-library>/ArduinoShieldBot.xml"
    waitFor(time);
#line 521 "EverythingShieldBot1.ino"
}

// Send a line of text over the USB serial port (SERIAL_BAUD baud).
template <typename ColcText0>
void Log(const ColcText0 &text) {
#line 1405 "<colc-library>/ArduinoShieldBot.xml"
    serialStart();
    colcPrintln(serialOut, text);
#line 530 "EverythingShieldBot1.ino"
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
#line 545 "EverythingShieldBot1.ino"
}

void loop() {
    int32_t n = 7;
    int32_t m = 0;
    m = -n + 3 * (n - 1) / 2 % 5;
    m += 2;
    m -= 1;
    m *= 3;
    m /= 2;
    n++;
    n--;
    bool flag = !(n == m) && n != 3 || n < m;
    bool other = !(!(n > m && n <= m) || n >= 0);
    String text = String("n is ") + n;
    text += "!";
    if (flag || other) {
        Log(describe(text, flag));
    }
    {
        int32_t inner = twice(n);
        Delay(inner);
    }
    stop(m);
}

String describe(String text, bool flag) {
    if (flag) {
        return text + ", flagged";
    }
    return text;
}

int32_t twice(int32_t x) {
    return x * 2;
}

bool positive(int32_t x) {
    return x > 0;
}

void stop(int32_t m) {
    if (positive(m)) {
        return;
    }
    Idle(-m);
}
