// generated from Delivery.commonlang by colc 0.1.0 for (ArduinoShieldBot, ShieldBot1) -- do not edit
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

bool GoTo(int32_t origin, int32_t destination);
void PickUp(int32_t item, int32_t room);
void PutDown(int32_t item, int32_t room);
void Idle(int32_t time);
template <typename ColcText0>
void Log(const ColcText0 &text);
void errand();
bool colc_achieve(int32_t goal);
void colc_observe(int32_t fact, bool holds);
bool colc_act(int32_t metamethod, int32_t a0, int32_t a1);
void colc_say(String text);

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
#line 95 "DeliveryShieldBot1.ino"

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
#line 171 "DeliveryShieldBot1.ino"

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
#line 309 "DeliveryShieldBot1.ino"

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
#line 465 "DeliveryShieldBot1.ino"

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
#line 492 "DeliveryShieldBot1.ino"

#line 1224 "<colc-library>/ArduinoShieldBot.xml"
// A whisker closes its switch to ground when it touches something.
bool pressed(uint8_t pin) {
    return digitalRead(pin) == LOW;
}
#line 499 "DeliveryShieldBot1.ino"

// Drive from room origin to room destination (a leg of a second); false when a bump on the way blocked it.
bool GoTo(int32_t origin, int32_t destination) {
#line 1424 "<colc-library>/ArduinoShieldBot.xml"
    // a second forward in 20 ms slices (the servos' frame), watching the
    // whiskers: a bump means the way is blocked, so back off and report the
    // failure. The last 20 ms stop the wheels, so the leg lasts 1000 ms.
    for (uint16_t driven = 0; driven < 980; driven += 20) {
        if (pressed(LEFT_WHISKER_PIN) || pressed(RIGHT_WHISKER_PIN)) {
            driveFor(SERVO_STOP_US - SERVO_SPEED_US, SERVO_STOP_US + SERVO_SPEED_US, 280);
            driveFor(SERVO_STOP_US, SERVO_STOP_US, 20);
            return false;
        }
        driveFor(SERVO_STOP_US + SERVO_SPEED_US, SERVO_STOP_US - SERVO_SPEED_US, 20);
    }
    driveFor(SERVO_STOP_US, SERVO_STOP_US, 20);
    return true;
#line 517 "DeliveryShieldBot1.ino"
}

// Pick item up from the floor of room.
void PickUp(int32_t item, int32_t room) {
#line 1453 "<colc-library>/ArduinoShieldBot.xml"
    // the LED is lit while the robot carries something
    pinMode(LED_PIN, OUTPUT);
    digitalWrite(LED_PIN, HIGH);
    driveFor(SERVO_STOP_US, SERVO_STOP_US, 200);
#line 527 "DeliveryShieldBot1.ino"
}

// Put the carried item down in room.
void PutDown(int32_t item, int32_t room) {
#line 1472 "<colc-library>/ArduinoShieldBot.xml"
    pinMode(LED_PIN, OUTPUT);
    digitalWrite(LED_PIN, LOW);
    driveFor(SERVO_STOP_US, SERVO_STOP_US, 200);
#line 536 "DeliveryShieldBot1.ino"
}

// Stand still, wheels held at stop, for time milliseconds.
void Idle(int32_t time) {
#line 1322 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US, SERVO_STOP_US, time);
#line 543 "DeliveryShieldBot1.ino"
}

// Send a line of text over the USB serial port (SERIAL_BAUD baud).
template <typename ColcText0>
void Log(const ColcText0 &text) {
#line 1405 "<colc-library>/ArduinoShieldBot.xml"
    serialStart();
    colcPrintln(serialOut, text);
#line 552 "DeliveryShieldBot1.ino"
}

// Script Delivery
int32_t errands = 0;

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
#line 570 "DeliveryShieldBot1.ino"
}

void loop() {
    if (errands == 0) {
        errand();
        errands++;
        Log(F("errand done"));
    }
    Idle(500);
}

void errand() {
    colc_achieve(1);
    colc_achieve(2);
}

// Goals (docs/language.md §14): what the robot believes of the world's facts
// that change, one bit each; the grounded actions and the compile-time plans as
// tables in flash; a search without recursion for a detour when a plan fails
// (commonlang/backends/cpp/goal_runtime.py says how it works)
typedef uint8_t ColcFact;
const uint8_t COLC_FACT_BYTES = 3;
const uint16_t COLC_ACTIONS = 24;
const uint8_t COLC_ARITY = 2;
const uint8_t COLC_DEPTH = 6;
const uint8_t COLC_PLAN_MAX = 12;
const uint32_t COLC_NODES = 1152;
const uint8_t COLC_FAILURES = 8;
const uint8_t COLC_LEARNT = 8;
// the facts that change, by number:
// 0 at(hall), 1 at(kitchen), 2 at(lab), 3 at(office), 4 carrying(book), 5 carrying(cup),
// 6 free(), 7 path(hall, kitchen), 8 path(hall, lab), 9 path(kitchen, hall),
// 10 path(kitchen, office), 11 path(lab, hall), 12 path(lab, office),
// 13 path(office, kitchen), 14 path(office, lab), 15 placed(book, hall),
// 16 placed(book, kitchen), 17 placed(book, lab), 18 placed(book, office),
// 19 placed(cup, hall), 20 placed(cup, kitchen), 21 placed(cup, lab),
// 22 placed(cup, office)
// per action: its preconditions, what it makes true, false, and on failure
// true and false, each list as its length and its fact numbers
const ColcFact colcActionFacts[248] PROGMEM = {
    2, 0, 7, 1, 1, 1, 0, 0, 1, 7,  // GoTo(hall, kitchen)
    2, 0, 8, 1, 2, 1, 0, 0, 1, 8,  // GoTo(hall, lab)
    2, 1, 9, 1, 0, 1, 1, 0, 1, 9,  // GoTo(kitchen, hall)
    2, 1, 10, 1, 3, 1, 1, 0, 1, 10,  // GoTo(kitchen, office)
    2, 2, 11, 1, 0, 1, 2, 0, 1, 11,  // GoTo(lab, hall)
    2, 2, 12, 1, 3, 1, 2, 0, 1, 12,  // GoTo(lab, office)
    3, 2, 6, 17, 1, 4, 2, 6, 17, 0, 0,  // PickUp(book, lab)
    2, 2, 4, 2, 6, 17, 1, 4, 0, 0,  // PutDown(book, lab)
    2, 3, 13, 1, 1, 1, 3, 0, 1, 13,  // GoTo(office, kitchen)
    2, 3, 14, 1, 2, 1, 3, 0, 1, 14,  // GoTo(office, lab)
    3, 3, 6, 22, 1, 5, 2, 6, 22, 0, 0,  // PickUp(cup, office)
    2, 4, 0, 2, 6, 15, 1, 4, 0, 0,  // PutDown(book, hall)
    2, 4, 1, 2, 6, 16, 1, 4, 0, 0,  // PutDown(book, kitchen)
    2, 4, 3, 2, 6, 18, 1, 4, 0, 0,  // PutDown(book, office)
    2, 5, 0, 2, 6, 19, 1, 5, 0, 0,  // PutDown(cup, hall)
    2, 5, 1, 2, 6, 20, 1, 5, 0, 0,  // PutDown(cup, kitchen)
    2, 5, 3, 2, 6, 22, 1, 5, 0, 0,  // PutDown(cup, office)
    2, 5, 2, 2, 6, 21, 1, 5, 0, 0,  // PutDown(cup, lab)
    3, 15, 0, 6, 1, 4, 2, 6, 15, 0, 0,  // PickUp(book, hall)
    3, 16, 1, 6, 1, 4, 2, 6, 16, 0, 0,  // PickUp(book, kitchen)
    3, 18, 3, 6, 1, 4, 2, 6, 18, 0, 0,  // PickUp(book, office)
    3, 19, 0, 6, 1, 5, 2, 6, 19, 0, 0,  // PickUp(cup, hall)
    3, 20, 1, 6, 1, 5, 2, 6, 20, 0, 0,  // PickUp(cup, kitchen)
    3, 21, 2, 6, 1, 5, 2, 6, 21, 0, 0,  // PickUp(cup, lab)
};
const uint16_t colcActionAt[24] PROGMEM = {
    0, 10, 20, 30, 40, 50, 60, 71, 81, 91, 101, 112, 122, 132, 142, 152,
    162, 172, 182, 193, 204, 215, 226, 237,
};
// per action: where the actions tested first by the same fact end (the tables
// are in that order: when it does not hold, none of them can run)
const uint16_t colcGroupEnd[24] PROGMEM = {
    2, 2, 4, 4, 8, 8, 8, 8, 11, 11, 11, 14, 14, 14, 18, 18,
    18, 18, 19, 20, 21, 22, 23, 24,
};
// per action: its metamethod and the objects it passes
const uint8_t colcActionCall[72] PROGMEM = {
    0, 0, 1, 0, 0, 3, 0, 1, 0, 0, 1, 2, 0, 3, 0, 0,
    3, 2, 1, 5, 3, 2, 5, 3, 0, 2, 1, 0, 2, 3, 1, 4,
    2, 2, 5, 0, 2, 5, 1, 2, 5, 2, 2, 4, 0, 2, 4, 1,
    2, 4, 2, 2, 4, 3, 1, 5, 0, 1, 5, 1, 1, 5, 2, 1,
    4, 0, 1, 4, 1, 1, 4, 3,
};
// per metamethod: how long what its failure taught is believed (ms, 0: always)
const uint32_t colcForgetMs[3] PROGMEM = {
    20000, 0, 0,
};
// the goals' plans (action numbers), and per plan position what the rest needs
const uint16_t colcPlanAt[3] PROGMEM = {
    0, 4, 10,
};
const uint16_t colcPlanSteps[10] PROGMEM = {
    0, 22, 3, 16, 9, 6, 4, 0, 12, 2,
};
const uint16_t colcNeedAt[2] PROGMEM = {
    0, 20,
};
const ColcFact colcNeeds[57] PROGMEM = {
    5, 0, 6, 7, 10, 20, 4, 1, 6, 10, 20, 3, 1, 5, 10, 2,
    3, 5, 1, 22, 7, 3, 6, 7, 9, 11, 14, 17, 6, 2, 6, 7,
    9, 11, 17, 5, 2, 4, 7, 9, 11, 4, 0, 4, 7, 9, 3, 1,
    4, 9, 3, 1, 9, 16, 2, 0, 16,
};
// object names, then metamethod names, for the log (each ends in a NUL)
const char colcNames[53] PROGMEM =
    "hall\0"
    "kitchen\0"
    "office\0"
    "lab\0"
    "cup\0"
    "book\0"
    "GoTo\0"
    "PickUp\0"
    "PutDown";
const uint16_t colcNameAt[9] PROGMEM = {
    0, 5, 13, 20, 24, 28, 33, 38, 45,
};
const uint8_t colcInitial[3] PROGMEM = {
    193, 127, 18,
};
uint8_t colcBelief[COLC_FACT_BYTES];
bool colcBeliefReady = false;

static void colcSayPlan(uint8_t goal, uint16_t steps);
static void colcSayFailed(uint16_t action);
static void colcSayForgot(uint16_t action);
static void colcSayReplan(uint8_t goal, uint16_t steps, uint16_t next);
static void colcSayGivenUp(uint8_t goal, uint8_t why);

// the search: one state per level, the action to try next at each level, the path
uint8_t colcLevels[COLC_DEPTH + 1][COLC_FACT_BYTES];
uint16_t colcTried[COLC_DEPTH];
// the plan being run when it is not the compile-time one: the steps of that plan
// that can still run, then a detour back onto it at position colcRejoinAt
uint16_t colcDetour[COLC_PLAN_MAX];
uint8_t colcDetourLength = 0;
uint8_t colcDetourAt = 0;
int16_t colcRejoinAt = -1;
int16_t colcNext = 0;       // the compile-time plan's next step otherwise
uint32_t colcVisited = 0;
uint16_t colcPath[COLC_DEPTH];      // the way the search found
uint8_t colcPathLength = 0;
int16_t colcFoundAt = -1;
// what failures taught, and when it is forgotten
ColcFact colcLearntFact[COLC_LEARNT];
uint16_t colcLearntAction[COLC_LEARNT];
uint32_t colcLearntUntil[COLC_LEARNT];
uint8_t colcLearntHeld[COLC_LEARNT];    // 0: slot free, 1: it held before, 2: it did not
const uint8_t COLC_FOUND = 0, COLC_NONE = 1, COLC_LIMIT = 2;

static void colcStart() {
    if (!colcBeliefReady) {
        memcpy_P(colcBelief, colcInitial, COLC_FACT_BYTES);
        colcBeliefReady = true;
    }
}

static bool colcHolds(const uint8_t *state, ColcFact fact) {
    return state[fact >> 3] & (1 << (fact & 7));
}

static void colcSet(uint8_t *state, ColcFact fact, bool holds) {
    if (holds) {
        state[fact >> 3] |= 1 << (fact & 7);
    } else {
        state[fact >> 3] &= ~(1 << (fact & 7));
    }
}

// whether every fact of the list at `at` in `list` holds; `at` moves past the list
static bool colcAllHold(const uint8_t *state, const ColcFact *list, uint16_t &at) {
    ColcFact count = pgm_read_byte(&list[at]);
    uint16_t end = at + 1 + count;
    bool all = true;
    for (uint16_t i = at + 1; i < end && all; i++) {
        all = colcHolds(state, pgm_read_byte(&list[i]));
    }
    at = end;
    return all;
}

static void colcSetAll(uint8_t *state, uint16_t &at, bool holds) {
    ColcFact count = pgm_read_byte(&colcActionFacts[at]);
    for (uint16_t i = at + 1; i <= at + count; i++) {
        colcSet(state, pgm_read_byte(&colcActionFacts[i]), holds);
    }
    at += 1 + count;
}

static void colcSkip(uint16_t &at) {
    at += 1 + pgm_read_byte(&colcActionFacts[at]);
}

static bool colcApplicable(const uint8_t *state, uint16_t action) {
    uint16_t at = pgm_read_word(&colcActionAt[action]);
    return colcAllHold(state, colcActionFacts, at);
}

// the first action from `action` on that can run in `state` (COLC_ACTIONS: none)
static uint16_t colcNextApplicable(const uint8_t *state, uint16_t action) {
    while (action < COLC_ACTIONS) {
        uint16_t at = pgm_read_word(&colcActionAt[action]);
        ColcFact count = pgm_read_byte(&colcActionFacts[at]);
        if (count && !colcHolds(state, pgm_read_byte(&colcActionFacts[at + 1]))) {
            action = pgm_read_word(&colcGroupEnd[action]);
            continue;
        }
        if (colcAllHold(state, colcActionFacts, at)) {
            return action;
        }
        action++;
    }
    return action;
}

// what a successful call makes true and false, or (failed) what its failure taught
static void colcApply(uint8_t *state, uint16_t action, bool failed) {
    uint16_t at = pgm_read_word(&colcActionAt[action]);
    colcSkip(at);
    if (failed) {
        colcSkip(at);
        colcSkip(at);
    }
    colcSetAll(state, at, true);
    colcSetAll(state, at, false);
}

// the largest j whose need holds in `state` (j = plan length: the goal holds), or -1
static int16_t colcRejoin(const uint8_t *state, uint8_t goal) {
    uint16_t at = pgm_read_word(&colcNeedAt[goal]);
    uint16_t steps = pgm_read_word(&colcPlanAt[goal + 1]) - pgm_read_word(&colcPlanAt[goal]);
    int16_t best = -1;
    for (uint16_t j = 0; j <= steps; j++) {
        if (colcAllHold(state, colcNeeds, at)) {
            best = j;
        }
    }
    return best;
}

static bool colcNeedHolds(const uint8_t *state, uint8_t goal, int16_t j) {
    uint16_t at = pgm_read_word(&colcNeedAt[goal]);
    for (int16_t k = 0; k < j; k++) {
        at += 1 + pgm_read_byte(&colcNeeds[at]);
    }
    return colcAllHold(state, colcNeeds, at);
}

static uint16_t colcPlanStep(uint8_t goal, int16_t j) {
    return pgm_read_word(&colcPlanSteps[pgm_read_word(&colcPlanAt[goal]) + j]);
}

// whether the rest of the detour can run from what the robot believes and leads
// back onto the plan
static bool colcDetourHolds(uint8_t goal) {
    uint8_t *state = colcLevels[0];
    memcpy(state, colcBelief, COLC_FACT_BYTES);
    for (uint8_t k = colcDetourAt; k < colcDetourLength; k++) {
        if (!colcApplicable(state, colcDetour[k])) {
            return false;
        }
        colcApply(state, colcDetour[k], false);
    }
    return colcNeedHolds(state, goal, colcRejoinAt);
}

static bool colcOnPath(const uint8_t *state, uint8_t depth) {
    for (uint8_t level = 0; level <= depth; level++) {
        if (memcmp(state, colcLevels[level], COLC_FACT_BYTES) == 0) {
            return true;
        }
    }
    return false;
}

// iterative deepening from colcLevels[0] to any need of the goal's plan, at most
// `deepest` steps and `budget` nodes: the shortest way (colcPath, colcPathLength,
// the plan position it leads to in colcFoundAt); none; or a limit reached
static uint8_t colcSearch(uint8_t goal, uint8_t deepest, uint32_t budget) {
    colcVisited = 0;
    colcPathLength = 0;
    colcFoundAt = colcRejoin(colcLevels[0], goal);
    if (colcFoundAt >= 0) {
        return COLC_FOUND;
    }
    for (uint8_t limit = 1; limit <= deepest; limit++) {
        bool cut = false;
        int16_t depth = 0;
        colcTried[0] = 0;
        while (depth >= 0) {
            uint16_t action = colcNextApplicable(colcLevels[depth], colcTried[depth]);
            if (action == COLC_ACTIONS) {
                depth--;
                continue;
            }
            colcTried[depth] = action + 1;
            uint8_t *child = colcLevels[depth + 1];
            memcpy(child, colcLevels[depth], COLC_FACT_BYTES);
            colcApply(child, action, false);
            if (colcOnPath(child, depth)) {
                continue;
            }
            if (++colcVisited > budget) {
                return COLC_LIMIT;
            }
            colcPath[depth] = action;
            colcFoundAt = colcRejoin(child, goal);
            if (colcFoundAt >= 0) {
                colcPathLength = depth + 1;
                return COLC_FOUND;
            }
            if (depth + 1 < limit) {
                depth++;
                colcTried[depth] = 0;
            } else {
                cut = true;
            }
        }
        if (!cut) {
            return COLC_NONE;
        }
    }
    return COLC_LIMIT;
}

// the steps of the plan being run that can still run, moved to the start of
// colcDetour, and in colcLevels[0] the state they lead to; returns how many
static uint8_t colcRunnable(uint8_t goal, uint16_t steps) {
    uint8_t *state = colcLevels[0];
    memcpy(state, colcBelief, COLC_FACT_BYTES);
    uint8_t kept = 0;
    int16_t from = colcNext;
    if (colcDetourAt < colcDetourLength) {
        for (uint8_t k = colcDetourAt; k < colcDetourLength; k++) {
            uint16_t action = colcDetour[k];
            if (!colcApplicable(state, action)) {
                return kept;
            }
            colcApply(state, action, false);
            colcDetour[kept++] = action;
        }
        from = colcRejoinAt;
    }
    for (int16_t j = from; j < (int16_t)steps && kept < COLC_PLAN_MAX; j++) {
        uint16_t action = colcPlanStep(goal, j);
        if (!colcApplicable(state, action)) {
            return kept;
        }
        colcApply(state, action, false);
        colcDetour[kept++] = action;
    }
    return kept;
}

// a new plan: the steps that can still run and a way from where they lead back onto
// the compile-time plan (a repair); or a way from where the robot is, if one is
// shorter (looked for with an eighth of the nodes when there is a repair)
static uint8_t colcReplan(uint8_t goal, uint16_t steps) {
    uint8_t kept = colcRunnable(goal, steps);
    uint8_t deepest = COLC_PLAN_MAX - kept < COLC_DEPTH ? COLC_PLAN_MAX - kept : COLC_DEPTH;
    uint8_t outcome = colcSearch(goal, deepest, COLC_NODES);
    uint16_t length = 0xFFFF;
    if (outcome == COLC_FOUND) {
        memcpy(&colcDetour[kept], colcPath, colcPathLength * sizeof(uint16_t));
        colcDetourLength = kept + colcPathLength;
        colcRejoinAt = colcFoundAt;
        length = colcDetourLength + steps - colcRejoinAt;
    }
    if (kept) {
        memcpy(colcLevels[0], colcBelief, COLC_FACT_BYTES);
        deepest = COLC_DEPTH;
        if (outcome == COLC_FOUND && length - 1 < deepest) {
            deepest = length - 1;
        }
        uint8_t direct = colcSearch(goal, deepest, outcome == COLC_FOUND ? COLC_NODES / 8
                                                                        : COLC_NODES);
        if (direct == COLC_FOUND && colcPathLength + steps - colcFoundAt < length) {
            memcpy(colcDetour, colcPath, colcPathLength * sizeof(uint16_t));
            colcDetourLength = colcPathLength;
            colcRejoinAt = colcFoundAt;
            outcome = COLC_FOUND;
        } else if (outcome != COLC_FOUND) {
            outcome = direct;
        }
    }
    colcDetourAt = 0;
    return outcome;
}

static void colcForgetExpired() {
    for (uint8_t slot = 0; slot < COLC_LEARNT; slot++) {
        if (colcLearntHeld[slot] && (int32_t)(millis() - colcLearntUntil[slot]) >= 0) {
            colcSet(colcBelief, colcLearntFact[slot], colcLearntHeld[slot] == 1);
            colcLearntHeld[slot] = 0;
            colcSayForgot(colcLearntAction[slot]);
        }
    }
}

// a fact a failure changed, believed until forgetMs have passed, then as before:
// its own slot if it is learnt again, else a free one, else the one due first
static void colcLearn(ColcFact fact, uint16_t action, uint32_t forgetMs) {
    uint8_t slot = COLC_LEARNT;
    for (uint8_t s = 0; s < COLC_LEARNT && slot == COLC_LEARNT; s++) {
        if (colcLearntHeld[s] && colcLearntFact[s] == fact) {
            slot = s;
        }
    }
    if (slot == COLC_LEARNT) {
        slot = 0;
        for (uint8_t s = 0; s < COLC_LEARNT; s++) {
            if (!colcLearntHeld[s]) {
                slot = s;
                break;
            }
            if ((int32_t)(colcLearntUntil[s] - colcLearntUntil[slot]) < 0) {
                slot = s;
            }
        }
        colcLearntHeld[slot] = colcHolds(colcBelief, fact) ? 1 : 2;
    }
    colcLearntFact[slot] = fact;
    colcLearntAction[slot] = action;
    colcLearntUntil[slot] = millis() + forgetMs;
}

static void colcLearnAll(uint16_t at, uint16_t action, uint32_t forgetMs) {
    ColcFact count = pgm_read_byte(&colcActionFacts[at]);
    for (uint16_t i = at + 1; i <= at + count; i++) {
        colcLearn(pgm_read_byte(&colcActionFacts[i]), action, forgetMs);
    }
}

// one step: the metamethod's call, then its effects or what its failure taught
static bool colcRun(uint16_t action) {
    const uint16_t at = action * (1 + COLC_ARITY);
    int32_t args[COLC_ARITY + 1];
    for (uint8_t i = 0; i < COLC_ARITY; i++) {
        args[i] = pgm_read_byte(&colcActionCall[at + 1 + i]);
    }
    uint8_t metamethod = pgm_read_byte(&colcActionCall[at]);
    bool done = colc_act(metamethod, args[0], args[1]);
    if (done) {
        colcApply(colcBelief, action, false);
        return true;
    }
    colcSayFailed(action);
    uint32_t forgetMs = pgm_read_dword(&colcForgetMs[metamethod]);
    if (forgetMs) {
        uint16_t facts = pgm_read_word(&colcActionAt[action]);
        colcSkip(facts);
        colcSkip(facts);
        colcSkip(facts);
        colcLearnAll(facts, action, forgetMs);
        colcSkip(facts);
        colcLearnAll(facts, action, forgetMs);
    }
    colcApply(colcBelief, action, true);
    return false;
}

// colc_observe: a sensor found that a fact holds or not
static void colcObserve(ColcFact fact, bool holds) {
    colcStart();
    colcSet(colcBelief, fact, holds);
    for (uint8_t slot = 0; slot < COLC_LEARNT; slot++) {
        if (colcLearntHeld[slot] && colcLearntFact[slot] == fact) {
            colcLearntHeld[slot] = 0;     // seen: no longer a guess to forget
        }
    }
}

// colc_achieve: run goal (from 1) until it holds; false when it was given up
static bool colcAchieve(uint8_t goal) {
    colcStart();
    goal--;
    uint16_t steps = pgm_read_word(&colcPlanAt[goal + 1]) - pgm_read_word(&colcPlanAt[goal]);
    colcDetourLength = 0;
    colcDetourAt = 0;
    colcNext = 0;
    if (colcRejoin(colcBelief, goal) < (int16_t)steps) {
        colcSayPlan(goal, steps);
    }
    uint8_t failures = 0;
    while (true) {
        colcForgetExpired();
        int16_t j = colcRejoin(colcBelief, goal);
        if (j == (int16_t)steps) {
            return true;
        }
        uint16_t action;
        if (colcDetourAt < colcDetourLength && j < colcRejoinAt && colcDetourHolds(goal)) {
            action = colcDetour[colcDetourAt++];
        } else if (j >= 0) {
            colcDetourLength = 0;
            colcDetourAt = 0;
            action = colcPlanStep(goal, j);
            colcNext = j + 1;
        } else {
            uint8_t outcome = colcReplan(goal, steps);
            if (outcome != COLC_FOUND) {
                colcSayGivenUp(goal, outcome);
                return false;
            }
            colcSayReplan(goal, colcDetourLength + steps - colcRejoinAt, colcDetour[0]);
            action = colcDetour[colcDetourAt++];
        }
        if (!colcRun(action) && ++failures > COLC_FAILURES) {
            colcSayGivenUp(goal, COLC_LIMIT + 1);
            return false;
        }
    }
}


// a line of the log: Log's
static void colcSay(const String &line) {
    colc_say(line);
}


// the log (Log): names from flash, a line at a time
const uint8_t COLC_LINE = 90;
const uint8_t colcArity[3] = {2, 2, 2};
static void colcName(String &line, uint16_t number) {
    for (uint16_t at = pgm_read_word(&colcNameAt[number]); ; at++) {
        char c = pgm_read_byte(&colcNames[at]);
        if (!c) {
            break;
        }
        line += c;
    }
}

static void colcActionText(String &line, uint16_t action) {
    const uint16_t at = action * (1 + COLC_ARITY);
    colcName(line, 6 + pgm_read_byte(&colcActionCall[at]));
    line += '(';
    uint8_t metamethod = pgm_read_byte(&colcActionCall[at]);
    for (uint8_t i = 0; i < colcArity[metamethod]; i++) {
        if (i) {
            line += F(", ");
        }
        colcName(line, pgm_read_byte(&colcActionCall[at + 1 + i]));
    }
    line += ')';
}

static void colcSayPlan(uint8_t goal, uint16_t steps) {
    String line = F("colc plan ");
    line += goal + 1;
    line += ':';
    bool first = true;
    for (uint16_t j = 0; j < steps; j++) {
        if (!first && line.length() > COLC_LINE) {
            colcSay(line);
            line = F("colc plan ");
            line += goal + 1;
            line += F(" continued:");
            first = true;
        }
        line += ' ';
        colcActionText(line, colcPlanStep(goal, j));
        if (j + 1 < steps) {
            line += ',';
        }
        first = false;
    }
    colcSay(line);
}

static void colcSayFailed(uint16_t action) {
    String line = F("colc failed: ");
    colcActionText(line, action);
    colcSay(line);
}

static void colcSayForgot(uint16_t action) {
    String line = F("colc forgets what the failure of ");
    colcActionText(line, action);
    line += F(" taught");
    colcSay(line);
}

static void colcSayReplan(uint8_t goal, uint16_t steps, uint16_t next) {
    String line = F("colc replan ");
    line += goal + 1;
    line += F(": ");
    line += steps;
    line += F(" step(s), next ");
    colcActionText(line, next);
    colcSay(line);
}

static void colcSayGivenUp(uint8_t goal, uint8_t why) {
    String line = F("colc: goal ");
    line += goal + 1;
    if (why == COLC_NONE) {
        line += F(" cannot be reached from here");
    } else if (why == COLC_LIMIT) {
        line += F(": search limit reached (");
        line += COLC_DEPTH;
        line += F(" steps, ");
        line += COLC_NODES;
        line += F(" nodes), given up");
    } else {
        line += F(" given up after ");
        line += COLC_FAILURES + 1;
        line += F(" failures");
    }
    colcSay(line);
}


bool colc_achieve(int32_t goal) {
    return colcAchieve(goal);
}

void colc_observe(int32_t fact, bool holds) {
    colcObserve(fact, holds);
}

bool colc_act(int32_t metamethod, int32_t a0, int32_t a1) {
    if (metamethod == 0) {
        return GoTo(a0, a1);
    }
    if (metamethod == 1) {
        PickUp(a0, a1);
        return true;
    }
    if (metamethod == 2) {
        PutDown(a0, a1);
        return true;
    }
    return false;
}

void colc_say(String text) {
    Log(text);
}
