// generated from Relay.commonlang by colc 0.1.0 for (ArduinoShieldBot, ShieldBot1) -- do not edit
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

// A string argument as C text (backends/cpp/texts.py): a literal's characters stay
// in flash (F("...")), a computed string's are read from RAM; a metamethod that
// takes C text reads it only through these, so both work and no String is built.
inline char colcTextAt(const __FlashStringHelper *text, uint16_t at) {
    return pgm_read_byte((const char *)text + at);
}

inline char colcTextAt(const char *text, uint16_t at) {
    return text[at];
}

template <typename Text>
uint16_t colcTextLength(Text text) {
    uint16_t length = 0;
    while (colcTextAt(text, length)) {
        length++;
    }
    return length;
}

template <typename A, typename B>
bool colcTextEquals(A a, B b) {
    for (uint16_t at = 0;; at++) {
        char c = colcTextAt(a, at);
        if (c != colcTextAt(b, at)) {
            return false;
        }
        if (!c) {
            return true;
        }
    }
}

// into `to`, which has room for it and its '\0'
template <typename Text>
void colcTextCopy(char *to, Text text) {
    uint16_t at = 0;
    while ((to[at] = colcTextAt(text, at))) {
        at++;
    }
}
#ifdef __AVR__

// The same through avr-libc where it has them (strcmp_P, strlen_P: the bridge links
// them already), so that each pair of text kinds is no loop of its own: Relay's
// Shield-Bot part 40 bytes
inline uint16_t colcTextLength(const __FlashStringHelper *text) {
    return strlen_P((const char *)text);
}

inline uint16_t colcTextLength(const char *text) {
    return strlen(text);
}

inline bool colcTextEquals(const __FlashStringHelper *a, const char *b) {
    return strcmp_P(b, (const char *)a) == 0;
}

inline bool colcTextEquals(const char *a, const __FlashStringHelper *b) {
    return strcmp_P(a, (const char *)b) == 0;
}

inline bool colcTextEquals(const char *a, const char *b) {
    return strcmp(a, b) == 0;
}

inline void colcTextCopy(char *to, const __FlashStringHelper *text) {
    strcpy_P(to, (const char *)text);
}

inline void colcTextCopy(char *to, const char *text) {
    strcpy(to, text);
}
#endif

// A text a robot keeps as its form: which of the forms the script passes it is,
// and its int (backends/cpp/texts.py, COLC_FORMS_); form 0 is none of them.
struct ColcForm {
    uint8_t form;
    int32_t number;
};

inline ColcForm colcForm(uint8_t form, int32_t number) {
    return ColcForm{form, number};
}

// A computed text of a literal, an int and a literal (the one after it may be
// missing: a null pointer) passed to a parameter whose helper reads the pieces
// itself (COLC_MADE_, backends/cpp/texts.py): no text is made, the helper writes
// the pieces where it would have written the text's characters.
struct ColcMade {
    const __FlashStringHelper *before;
    int32_t number;
    const __FlashStringHelper *after;
};

inline ColcMade colcMade(const __FlashStringHelper *before, int32_t number,
                         const __FlashStringHelper *after) {
    return ColcMade{before, number, after};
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

// What the script passes to its metamethods, for the robot's tables (backends/cpp/texts.py)
#define COLC_FORMS_ReceivedMessage_message "N" "g1handover1#\000" "ok\000" "N" "g1fail:EV3_1:ShieldBot1#\000" "\000" "N" "g1fail:ShieldBot1:EV3_1#\000" "ok\000"
#define COLC_LIST_Publish_topic "colc/relay/ev3_1\000"
#define COLC_LIST_Subscribe_topic "colc/relay/shieldbot1\000"
#define COLC_LONGEST_Subscribe_topic 21
#define COLC_MADE_Publish_message 1
#define COLC_MOST_Publish_message 37
#define COLC_PIECES_Publish_message "g1handover1#\000" "g1fail:EV3_1:ShieldBot1#\000" "ok\000" "g1fail:ShieldBot1:EV3_1#\000"
#define COLC_PIECES_Publish_topic "colc/relay/ev3_1\000"
#define COLC_PIECES_Subscribe_topic "colc/relay/shieldbot1\000"
#define COLC_TEXTS_Subscribe_topic 1

// The forms' tables, in flash once: a helper reads its table here, and a literal
// the script passes elsewhere that a table holds is named in it (backends/cpp/texts.py)
const char colcForms_ReceivedMessage_message[] PROGMEM = COLC_FORMS_ReceivedMessage_message;

// Texts the script passes at several places, once in flash, or in a forms table that
// holds them (backends/cpp/flash_pool.py);
// another core (a host's stand-in, the ESP8266's) has each place's own F() as before
#ifdef __AVR__
const char colcLiteral1_[] PROGMEM = "colc/relay/ev3_1";
#define colcLiteral1 ((const __FlashStringHelper *)colcLiteral1_)
#define colcLiteral2 ((const __FlashStringHelper *)(colcForms_ReceivedMessage_message + 1))
#define colcLiteral3 ((const __FlashStringHelper *)(colcForms_ReceivedMessage_message + 18))
#define colcLiteral4 ((const __FlashStringHelper *)(colcForms_ReceivedMessage_message + 14))
#define colcLiteral5 ((const __FlashStringHelper *)(colcForms_ReceivedMessage_message + 45))
#else
#define colcLiteral1 F("colc/relay/ev3_1")
#define colcLiteral2 F("g1handover1#")
#define colcLiteral3 F("g1fail:EV3_1:ShieldBot1#")
#define colcLiteral4 F("ok")
#define colcLiteral5 F("g1fail:ShieldBot1:EV3_1#")
#endif

bool GoTo(int32_t origin, int32_t destination);
void PickUp(int32_t item, int32_t room);
void PutDown(int32_t item, int32_t room);
void Idle(int32_t time);
template <typename ColcText0>
void Log(const ColcText0 &text);
void StartConnection();
template <typename ColcText0>
void Subscribe(ColcText0 topic);
template <typename ColcText0, typename ColcText1>
void Publish(ColcText0 topic, ColcText1 message);
template <typename ColcText0>
bool ReceivedMessage(ColcText0 message);
void Delay(int32_t time);
void colc_team_connect();
void colc_team_serve();
void colc_team_achieve_1();
void colc_team_finish_1();
void colc_team_fail_1();
void colc_team_stop_1();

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
#line 239 "Relay_ShieldBot1ShieldBot1.ino"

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
#line 258 "Relay_ShieldBot1ShieldBot1.ino"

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
#line 334 "Relay_ShieldBot1ShieldBot1.ino"

#line 176 "<colc-library>/ArduinoShieldBot.xml"
    // What the bridge sends, as it arrives: the UART's "receive complete"
    // interrupt (in serialRing, which has the serial line's interrupts) puts each
    // byte here, and the bridge's service steps read it. One answer line is on
    // its way at a time, and steps come at least every few milliseconds (23
    // bytes' time). (The interrupt's code is a macro so that only the programs
    // that talk have the ring and the interrupt.)
    char bridgeIn[64];
    uint8_t bridgeInHead = 0;
    volatile uint8_t bridgeInCount = 0;
#define COLC_SERIAL_RECEIVED(c) if (bridgeInCount < sizeof bridgeIn) { bridgeIn[(bridgeInHead + bridgeInCount) % sizeof bridgeIn] = (c); bridgeInCount++; }
#line 347 "Relay_ShieldBot1ShieldBot1.ino"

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
#line 485 "Relay_ShieldBot1ShieldBot1.ino"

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
#line 641 "Relay_ShieldBot1ShieldBot1.ino"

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
#line 668 "Relay_ShieldBot1ShieldBot1.ino"

#line 510 "<colc-library>/ArduinoShieldBot.xml"
    // Messaging through `colc bridge`, which relays between this serial line and an
    // MQTT broker (docs/mqtt.md describes the line protocol). The board asks for
    // one message at a time ("poll") and reads the answer at once, so no more than
    // one line is ever in flight: the Uno's serial input buffer holds only 64
    // bytes while a metamethod like MoveForward blocks. Buffers are fixed: the Uno
    // has 2 KB of RAM. Every protocol line is "@mqtt BODY *LLCCCC": it starts at
    // the '@' (which no field holds: it is escaped) and ends with the length and
    // the CRC-16 of BODY, so a stray byte can neither merge into a line nor
    // change one unnoticed. What is not a protocol line is not for the board; the
    // bridge shows the board's own lines (Log) as its output.
    //
    // The tables are as big as the script needs (backends/cpp/texts.py): when
    // every Subscribe names a literal, the table keeps where each of them is in
    // flash, one entry per topic the script names; otherwise copies of up to
    // MQTT_TOPICS topics. When every ReceivedMessage asks for a literal, a queued
    // message is kept as the number of the literal it is (1, 2, ... in the order
    // of COLC_LIST_ReceivedMessage_message), and any other payload as 0, which no
    // ReceivedMessage takes but which keeps its place in the queue (so the oldest
    // still goes first when it is full). When each asks for a literal or for a
    // literal, an int and a literal ("g1handover1#" + round + "ok": the forms of
    // COLC_FORMS_ReceivedMessage_message), a queued message is kept as the number
    // of the form it has and its int (5 bytes, not MQTT_PAYLOAD_LIMIT + 1).
    // When every topic is a literal, colc knows whether one is longer than
    // MQTT_TOPIC_LIMIT (Subscribe then needs no look at its length), and when they
    // are all the same text, that a topic kept already is the one asked for.
#ifdef COLC_LONGEST_Subscribe_topic
    const bool BRIDGE_LONG_TOPICS = COLC_LONGEST_Subscribe_topic > MQTT_TOPIC_LIMIT;
#else
    const bool BRIDGE_LONG_TOPICS = true;
#endif
#ifdef COLC_TEXTS_Subscribe_topic
    const bool BRIDGE_ONE_TOPIC = COLC_TEXTS_Subscribe_topic == 1;
    const uint8_t BRIDGE_TOPICS = COLC_TEXTS_Subscribe_topic < MQTT_TOPICS ? COLC_TEXTS_Subscribe_topic
                                                                           : MQTT_TOPICS;
    typedef const __FlashStringHelper *BridgeTopic;
    inline void bridgeTopicStore(BridgeTopic &slot, BridgeTopic topic) {
        slot = topic;
    }
#else
    const bool BRIDGE_ONE_TOPIC = false;
    const uint8_t BRIDGE_TOPICS = MQTT_TOPICS;
    typedef char BridgeTopic[MQTT_TOPIC_LIMIT + 1];
    template <typename Text>
    void bridgeTopicStore(char *slot, Text topic) {
        colcTextCopy(slot, topic);
    }
#endif
    // And when every topic and payload is made of literals and ints, colc knows at
    // compile time whether any has a character to escape (an int's digits and '-'
    // have none), and when every filter is a literal, whether one has a wildcard:
    // without, the board neither escapes nor matches wildcards.
    constexpr bool bridgeIsOneOf(char c, const char *of) {
        return *of && (c == *of || bridgeIsOneOf(c, of + 1));
    }

    constexpr bool bridgeHolds(const char *text, unsigned size, const char *of) {
        return size && (bridgeIsOneOf(*text, of) || bridgeHolds(text + 1, size - 1, of));
    }

    // The bytes of the longest text of a list once escaped (each of `of` takes two).
    constexpr unsigned bridgeLongest(const char *text, unsigned size, const char *of,
                                     unsigned run = 0, unsigned most = 0) {
        return !size ? most
             : !*text ? bridgeLongest(text + 1, size - 1, of, 0, run > most ? run : most)
             : bridgeLongest(text + 1, size - 1, of, run + 1 + bridgeIsOneOf(*text, of), most);
    }

#if defined(COLC_PIECES_Subscribe_topic) && defined(COLC_PIECES_Publish_topic) && \
    defined(COLC_PIECES_Publish_message)
    constexpr bool BRIDGE_ESCAPES =
        bridgeHolds(COLC_PIECES_Subscribe_topic, sizeof COLC_PIECES_Subscribe_topic, "\\\n\r@ ") ||
        bridgeHolds(COLC_PIECES_Publish_topic, sizeof COLC_PIECES_Publish_topic, "\\\n\r@ ") ||
        bridgeHolds(COLC_PIECES_Publish_message, sizeof COLC_PIECES_Publish_message, "\\\n\r@");
#else
    const bool BRIDGE_ESCAPES = true;
#endif
#if defined(COLC_LIST_Subscribe_topic) && defined(COLC_LIST_Publish_topic) && \
    defined(COLC_LIST_Publish_message)
    // whether a "sub TOPIC" or "pub TOPIC PAYLOAD" BODY can be longer than the
    // room bridgeBegin() looks for (a poll's is 22 bytes at the most)
    constexpr bool BRIDGE_LONG_LINES =
        3 + 1 + bridgeLongest(COLC_LIST_Subscribe_topic COLC_LIST_Publish_topic,
                              sizeof(COLC_LIST_Subscribe_topic COLC_LIST_Publish_topic), "\\\n\r@ ") +
        1 + bridgeLongest(COLC_LIST_Publish_message, sizeof COLC_LIST_Publish_message, "\\\n\r@") >
        MQTT_LINE_LIMIT - 14;
#elif defined(COLC_LIST_Subscribe_topic) && defined(COLC_LIST_Publish_topic) && \
    defined(COLC_MOST_Publish_message)
    // the same with payloads made of literals and ints (a team's hand-overs): at
    // most COLC_MOST_ bytes, each escaped into two at the most
    constexpr bool BRIDGE_LONG_LINES =
        3 + 1 + bridgeLongest(COLC_LIST_Subscribe_topic COLC_LIST_Publish_topic,
                              sizeof(COLC_LIST_Subscribe_topic COLC_LIST_Publish_topic), "\\\n\r@ ") +
        1 + (BRIDGE_ESCAPES ? 2 : 1) * COLC_MOST_Publish_message > MQTT_LINE_LIMIT - 14;
#else
    const bool BRIDGE_LONG_LINES = true;
#endif
#ifdef COLC_LIST_Subscribe_topic
    constexpr bool BRIDGE_WILDCARDS =
        bridgeHolds(COLC_LIST_Subscribe_topic, sizeof COLC_LIST_Subscribe_topic, "+#");
#else
    const bool BRIDGE_WILDCARDS = true;
#endif
#ifdef COLC_LIST_ReceivedMessage_message
    typedef uint8_t BridgeMessage;
#elif defined(COLC_FORMS_ReceivedMessage_message)
    typedef ColcForm BridgeMessage;
#else
    typedef char BridgeMessage[MQTT_PAYLOAD_LIMIT + 1];
#endif
    BridgeTopic bridgeTopics[BRIDGE_TOPICS];
    uint8_t bridgeTopicCount = 0;
    BridgeMessage bridgeQueue[MQTT_QUEUE_LIMIT];
    uint8_t bridgeQueued = 0;
    char bridgeLine[MQTT_LINE_LIMIT + 1];
    uint8_t bridgeLineLength = 0;
    bool bridgeInLine = false;      // between an '@' and the end of its line
    bool bridgeOverflow = false;
    bool bridgeUp = false;          // the bridge answers and has a broker
    bool bridgeAnswering = false;   // the bridge answered one of the last polls
    uint8_t bridgeMissed = 0;       // polls in a row without an answer
    uint16_t bridgeEpoch = 0;       // of the bridge's last "up"; every poll echoes it
    uint8_t bridgeTaken = 0;        // number of the last message taken; polls echo it
    uint16_t bridgePolledAt = 0;    // low 16 bits of millis(): polls are at most a second apart
    uint16_t bridgeWaitedAt = 0;    // when a wait point last served
    bool bridgeWaiting = false;     // a poll is out and its answer not yet read
    bool bridgeMore = false;        // the last answer was a message: more may wait
    uint16_t bridgeCrc;             // of the line being sent

    uint8_t bridgeSent;             // bytes of its BODY so far

    // CRC-16/CCITT-FALSE: polynomial 0x1021, starting from 0xFFFF.
    uint16_t bridgeCrcAdd(uint16_t crc, char c) {
        crc ^= (uint16_t)(uint8_t)c << 8;
        for (uint8_t bit = 0; bit < 8; bit++) {
            crc = (crc & 0x8000) ? (uint16_t)((crc << 1) ^ 0x1021) : (uint16_t)(crc << 1);
        }
        return crc;
    }

    bool bridgeLost;                // a line longer than its room (a long computed topic)

    // A byte of BODY. bridgeBegin() made sure of room for the longest line the
    // protocol makes; a longer one (a computed topic or payload can make it) takes
    // more only while the ring has it, and is otherwise dropped whole by bridgeEnd().
    void bridgePut(char c) {
        bridgeCrc = bridgeCrcAdd(bridgeCrc, c);
        if (++bridgeSent > MQTT_LINE_LIMIT - 14 && BRIDGE_LONG_LINES && serialOutSize &&
            serialFree() < serialLineLength + 1 + 9) {      // c and " *LLCCCC\n"
            bridgeLost = true;
        }
        if (!bridgeLost) {
            serialPut(c);
        }
    }

    // (not inlined: bridgeEnd's two calls, a loop of variable shifts each, cost 40
    // bytes more than one function)
    __attribute__((noinline)) void bridgePutHex(uint16_t value, int8_t digits) {
        for (int8_t shift = 4 * (digits - 1); shift >= 0; shift -= 4) {
            uint8_t digit = (value >> shift) & 0xF;
            serialPut(digit < 10 ? '0' + digit : 'A' - 10 + digit);
        }
    }

    template <typename Text>
    void bridgePutText(Text text) {
        for (uint16_t at = 0; char c = colcTextAt(text, at); at++) {
            bridgePut(c);
        }
    }

    // '\\', newline, CR and '@' are escaped everywhere, a space also in topics (it ends
    // the field): the code of c's escape, or 0 when it stands for itself.
    char bridgeEscape(char c, bool topic) {
        return c == '\\' ? '\\' : c == '\n' ? 'n' : c == '\r' ? 'r' : c == '@' ? 'a'
             : (c == ' ' && topic) ? 's' : 0;
    }

#if defined(COLC_FORMS_ReceivedMessage_message) || defined(COLC_MADE_Publish_message)
    // An int's digits, as the language writes it (one function for the polls'
    // numbers and the messages' ints).
    __attribute__((noinline)) void bridgePutInt(int32_t n) {
        char digits[12];
        bridgePutText((const char *)ltoa(n, digits, 10));
    }
#endif

    void bridgePutNumber(uint16_t n) {
#if defined(COLC_FORMS_ReceivedMessage_message) || defined(COLC_MADE_Publish_message)
        // (reading forms or sending ints links avr-libc's ltoa already: its digits, no
        // loop of our own)
        bridgePut(' ');
        bridgePutInt(n);
#else
        char digits[6];
        uint8_t at = sizeof digits - 1;
        digits[at] = '\0';
        do {
            digits[--at] = (char)('0' + n % 10);
            n /= 10;
        } while (n);
        bridgePut(' ');
        bridgePutText(digits + at);
#endif
    }

    template <typename Text>
    void bridgePutEscaped(Text text, bool topic) {
        for (uint16_t at = 0; char c = colcTextAt(text, at); at++) {
            char code = BRIDGE_ESCAPES ? bridgeEscape(c, topic) : 0;
            if (code) {
                bridgePut('\\');
                bridgePut(code);
            } else {
                bridgePut(c);
            }
        }
    }

    // A line goes into the serial ring whole (the longest the protocol makes is
    // MQTT_LINE_LIMIT + 1 bytes) or not at all: false when there is no room.
    // The protocol makes good a lost poll or sub line; a lost pub is lost.
    bool bridgeBegin(const __FlashStringHelper *verb) {
        if (serialOutSize && serialFree() < MQTT_LINE_LIMIT + 1) {
            return false;
        }
        serialPutText(F("@mqtt "));
        bridgeCrc = 0xFFFF;
        bridgeSent = 0;
        bridgeLost = false;
        bridgePutText(verb);
        return true;
    }

    void bridgeEnd() {
        if (bridgeLost) {               // taken back: none of it was handed over
            serialLineLength = 0;
            return;
        }
        serialPutText(F(" *"));
        bridgePutHex(bridgeSent, 2);
        bridgePutHex(bridgeCrc, 4);
        serialPut('\n');
    }

    template <typename Topic, typename Payload>
    void bridgeSend(const __FlashStringHelper *verb, Topic topic, Payload payload) {
        if (!bridgeBegin(verb)) {
            return;
        }
        bridgePut(' ');
        bridgePutEscaped(topic, true);
        if (payload) {
            bridgePut(' ');
            bridgePutEscaped(payload, false);
        }
        bridgeEnd();
    }
#ifdef COLC_MADE_Publish_message

    // A message made of a literal, an int and a literal (a team's "g1handover1#" +
    // round) is passed as those pieces (ColcMade, backends/cpp/texts.py) and written
    // into the line as they are: no text is made for it. One send for all of them,
    // its pieces in registers (a ColcMade passed whole would go on the stack).
    template <typename Topic>
    __attribute__((noinline)) void bridgeSendMade(const __FlashStringHelper *verb, Topic topic,
                                                  const __FlashStringHelper *before, int32_t number,
                                                  const __FlashStringHelper *after) {
        if (!bridgeBegin(verb)) {
            return;
        }
        bridgePut(' ');
        bridgePutEscaped(topic, true);
        bridgePut(' ');
        bridgePutEscaped(before, false);
        bridgePutInt(number);
        if (after) {
            bridgePutEscaped(after, false);
        }
        bridgeEnd();
    }

    template <typename Topic>
    inline void bridgeSend(const __FlashStringHelper *verb, Topic topic, ColcMade payload) {
        bridgeSendMade(verb, topic, payload.before, payload.number, payload.after);
    }
#endif

    // Undo the escapes in place; false for a malformed field.
    bool bridgeUnescape(char *text) {
        char *out = text;
        for (char *in = text; *in; in++) {
            char c = *in;
            if (c == '\\') {              // (a '\\' at the end meets the '\0': malformed)
                switch (*++in) {
                case '\\': break;
                case 'n': c = '\n'; break;
                case 'r': c = '\r'; break;
                case 's': c = ' '; break;
                case 'a': c = '@'; break;
                default: return false;
                }
            }
            *out++ = c;
        }
        *out = '\0';
        return true;
    }

    // MQTT topic matching: '+' is one level, '#' the rest ("a/#" also matches "a").
    template <typename Filter>
    bool bridgeMatches(Filter filter, const char *topic) {
        if (!BRIDGE_WILDCARDS) {
            return colcTextEquals(filter, topic);
        }
        for (uint16_t at = 0; char f = colcTextAt(filter, at); at++) {
            if (f == '#') {
                return true;
            }
            if (f == '+') {
                while (*topic && *topic != '/') {
                    topic++;
                }
                continue;
            }
            if (f != *topic) {
                return f == '/' && colcTextAt(filter, at + 1) == '#' && !*topic;
            }
            topic++;
        }
        return !*topic;
    }

    // A message for a topic the board did not subscribe to is ignored.
    bool bridgeWants(const char *topic) {
        for (uint8_t i = 0; i < bridgeTopicCount; i++) {
            if (bridgeMatches(bridgeTopics[i], topic)) {
                return true;
            }
        }
        return false;
    }

#ifdef COLC_LIST_ReceivedMessage_message
    const char bridgeWanted[] PROGMEM = COLC_LIST_ReceivedMessage_message;

    // The number of the literal a text is, 0 for none.
    template <typename Text>
    uint8_t bridgeCode(Text text) {
        const char *wanted = bridgeWanted;
        for (uint8_t code = 1; code <= COLC_TEXTS_ReceivedMessage_message; code++) {
            if (colcTextEquals(text, (const __FlashStringHelper *)wanted)) {
                return code;
            }
            wanted += strlen_P(wanted) + 1;
        }
        return 0;
    }

    inline void bridgeKeep(BridgeMessage &slot, const char *payload) {
        slot = bridgeCode(payload);
    }

    // What a message is kept as in the queue.
    template <typename Text>
    inline uint8_t bridgeKept(Text message) {
        return bridgeCode(message);
    }

    inline bool bridgeIs(BridgeMessage slot, uint8_t kept) {
        return slot == kept;
    }
#elif defined(COLC_FORMS_ReceivedMessage_message)
    // Each form is 'L' and its literal, or 'N' and the literals before and after
    // its int, each ended by '\0'; a '\0' ends the list.
    // (the sketch's copy in flash: a literal passed elsewhere is named in it, texts.py)
    const char *const bridgeForms = colcForms_ReceivedMessage_message;

    // Whether an int written as the language prints one (no '+', no leading zero,
    // no "-0", 32 bits) is at `at`: it is then in `number` and `at` after it. So
    // a form and its int give one text back, and two texts are the same exactly
    // when they are read as the same form and int. (Read, then written again and
    // compared: whatever is not an int's own writing differs.)
    bool bridgeFormInt(const char *&at, int32_t &number) {
        const char *end = at + (*at == '-');
        uint32_t magnitude = 0;
        while (*end >= '0' && *end <= '9') {
            magnitude = magnitude * 10 + (*end++ - '0');
        }
        number = *at == '-' ? -magnitude : magnitude;
        char digits[12];
        ltoa(number, digits, 10);
        uint8_t length = end - at;
        if (strncmp(digits, at, length) != 0 || digits[length]) {
            return false;       // (strncmp stops at the end of the digits)
        }
        at = end;
        return true;
    }

    // The number of the first form a text has, 0 for none; its int in `number`
    // (texts.py makes sure that no form's int is followed by a digit, so that
    // each text of a form has one).
    uint8_t bridgeForm(const char *text, int32_t &number) {
        const char *form = bridgeForms;
        for (uint8_t code = 1; char kind = pgm_read_byte(form++); code++) {
            const char *at = text;
            bool fits = true;
            number = 0;
            // the literal, or the literals before and after the int
            for (bool before = kind == 'N';; before = false) {
                for (char c; (c = pgm_read_byte(form++));) {
                    if (fits && *at == c) {     // (c is no '\0': never past the text's end)
                        at++;
                    } else {
                        fits = false;
                    }
                }
                if (!before) {
                    break;
                }
                fits = fits && bridgeFormInt(at, number);
            }
            if (fits && !*at) {
                return code;
            }
        }
        return 0;
    }

    inline void bridgeKeep(BridgeMessage &slot, const char *payload) {
        slot.form = bridgeForm(payload, slot.number);
    }

    // What the text ReceivedMessage asks for is read as. (A reading gives its text
    // back, so one longer than any queued message is none of theirs.)
    inline BridgeMessage bridgeKept(const char *message) {
        BridgeMessage read;
        read.form = bridgeForm(message, read.number);
        return read;
    }

    // What colc passes ReceivedMessage when its texts are made at run time is the
    // form itself (backends/cpp/texts.py, form_parameters), which is what reading
    // its text would give: taken when a queued message has it. (A text longer than
    // a queued payload can be has a form and an int that no queued message has: a
    // reading gives its text back.) The two fields apart, not a struct: half the code.
    bool bridgeTakeForm(uint8_t form, int32_t number) {
        BridgeMessage *end = bridgeQueue + bridgeQueued;
        for (BridgeMessage *slot = bridgeQueue; slot < end; slot++) {
            if (slot->form == form && slot->number == number) {
                memmove(slot, slot + 1, (char *)end - (char *)(slot + 1));
                bridgeQueued--;
                return true;
            }
        }
        return false;
    }

    inline bool bridgeTake(ColcForm message) {
        return bridgeTakeForm(message.form, message.number);
    }

    // (in flash: copied first, and one too long to copy is none of them)
    template <typename Text>
    BridgeMessage bridgeKept(Text message) {
        char text[MQTT_PAYLOAD_LIMIT + 2];
        uint8_t length = 0;
        while (length <= MQTT_PAYLOAD_LIMIT && (text[length] = colcTextAt(message, length))) {
            length++;
        }
        text[length] = '\0';
        return bridgeKept((const char *)text);
    }

    inline bool bridgeIs(const BridgeMessage &slot, const BridgeMessage &kept) {
        return kept.form && slot.form == kept.form && slot.number == kept.number;
    }
#else
    inline void bridgeKeep(BridgeMessage &slot, const char *payload) {
        strcpy(slot, payload);
    }

    template <typename Text>
    inline Text bridgeKept(Text message) {
        return message;
    }

    template <typename Text>
    inline bool bridgeIs(const BridgeMessage &slot, Text message) {
        return colcTextEquals(message, slot);
    }
#endif

#ifdef COLC_GOAL_TOPIC
    bool colcGoalOffered(const char *payload);      // the goal service's (backends/cpp/goal_requests.py)
#endif

    void bridgeEnqueue(const char *payload) {
        if (strlen(payload) > MQTT_PAYLOAD_LIMIT) {
            return;
        }
        if (bridgeQueued == MQTT_QUEUE_LIMIT) {  // full: the oldest message goes
            memmove(&bridgeQueue[0], &bridgeQueue[1], sizeof bridgeQueue - sizeof bridgeQueue[0]);
            bridgeQueued--;
        }
        bridgeKeep(bridgeQueue[bridgeQueued++], payload);
    }

    // Takes the oldest message that is `message`: true when there was one.
    template <typename Text>
    bool bridgeTake(Text message) {
        if (!bridgeQueued) {
            return false;
        }
        auto kept = bridgeKept(message);
        for (uint8_t i = 0; i < bridgeQueued; i++) {
            if (bridgeIs(bridgeQueue[i], kept)) {
                memmove(&bridgeQueue[i], &bridgeQueue[i + 1], (bridgeQueued - i - 1) * sizeof bridgeQueue[0]);
                bridgeQueued--;
                return true;
            }
        }
        return false;
    }

    void bridgeSubscribeAll() {
        for (uint8_t i = 0; i < bridgeTopicCount; i++) {
            bridgeSend(F("sub"), bridgeTopics[i], (const char *)0);
        }
    }

    // The BODY of a received line ("@mqtt BODY *LLCCCC"), or 0 when its check fails.
    char *bridgeBody(char *line, uint8_t length) {
        if (length < 6 + 1 + 8 || strncmp_P(line, PSTR("@mqtt "), 6) != 0 || line[length - 8] != ' ' ||
            line[length - 7] != '*') {
            return 0;
        }
        uint8_t bodyLength = length - 6 - 8;
        uint16_t crc = 0xFFFF, check = 0;
        for (uint8_t i = 6; i < length - 8; i++) {
            crc = bridgeCrcAdd(crc, line[i]);
        }
        for (uint8_t i = length - 6; i < length; i++) {
            char c = line[i];
            if (c >= '0' && c <= '9') {
                check = (uint16_t)(check << 4 | (c - '0'));
            } else if (c >= 'A' && c <= 'F') {
                check = (uint16_t)(check << 4 | (c - 'A' + 10));
            } else {
                return 0;
            }
            if (i == length - 5) {       // the two digits of the length
                if (check != bodyLength) {
                    return 0;
                }
                check = 0;
            }
        }
        if (crc != check) {
            return 0;
        }
        line[length - 8] = '\0';
        return line + 6;
    }

    // The decimal number at `at`, which is left after its digits (the bridge's
    // numbers are plain digits: strtoul, 500 bytes of flash, is not needed; a
    // number over 65535 keeps its low 16 bits, as strtoul's cast did).
    uint16_t bridgeNumber(char *&at) {
        uint16_t n = 0;
        while (*at >= '0' && *at <= '9') {
            n = n * 10 + (*at++ - '0');
        }
        return n;
    }

    // One answer of the bridge: "up EPOCH" (fresh: send the subscriptions again),
    // "idle", "down" (no broker) or "msg NUMBER TOPIC PAYLOAD" (sent again until a
    // poll says it was taken, so a repeated NUMBER is a message the board has).
    void bridgeHandle(char *body) {
        bridgeAnswering = true;
        bridgeMissed = 0;
        bridgeWaiting = false;
        bridgeMore = strncmp_P(body, PSTR("msg "), 4) == 0;
        if (strncmp_P(body, PSTR("up "), 3) == 0) {
            bridgeUp = true;
            char *at = body + 3;
            bridgeEpoch = bridgeNumber(at);
            bridgeTaken = 0;
            bridgeSubscribeAll();
        } else if (strcmp_P(body, PSTR("idle")) == 0) {
            bridgeUp = true;
        } else if (strcmp_P(body, PSTR("down")) == 0) {
            bridgeUp = false;
        } else if (bridgeMore) {
            bridgeUp = true;
            char *topic = body + 4;
            uint8_t number = (uint8_t)bridgeNumber(topic);
            if (number == bridgeTaken || *topic != ' ') {
                return;
            }
            bridgeTaken = number;
            topic++;
            char *payload = strchr(topic, ' ');
            if (!payload) {
                return;
            }
            *payload++ = '\0';
            if (bridgeUnescape(topic) && bridgeUnescape(payload) && bridgeWants(topic)) {
#ifdef COLC_GOAL_TOPIC
                // goals at run time: a request goes to the goal service's queue
                if (colcTextEquals(F(COLC_GOAL_TOPIC), topic) && colcGoalOffered(payload)) {
                    return;
                }
#endif
                bridgeEnqueue(payload);
            }
        }
    }

    // Read what has arrived; true once a whole line was handled. A line starts at
    // an '@': what came before it was noise.
    bool bridgeRead() {
        while (bridgeInCount) {
            char c = bridgeIn[bridgeInHead];
            bridgeInHead = (bridgeInHead + 1) % sizeof bridgeIn;
            cli();
            bridgeInCount--;
            sei();
            if (c == '@') {
                bridgeInLine = true;
                bridgeOverflow = false;
                bridgeLineLength = 0;
            }
            if (!bridgeInLine || c == '\r') {
                continue;
            }
            if (c == '\n') {
                bridgeInLine = false;
                bridgeLine[bridgeLineLength] = '\0';
                char *body = bridgeOverflow ? 0 : bridgeBody(bridgeLine, bridgeLineLength);
                if (body) {
                    bridgeHandle(body);
                    return true;
                }
            } else if (bridgeLineLength < MQTT_LINE_LIMIT) {
                bridgeLine[bridgeLineLength++] = c;
            } else {
                bridgeOverflow = true;  // too long for the board: the line is dropped
            }
        }
        return false;
    }

    // Ask the bridge for its state and one message; the answer is read by a
    // later step of the service, so the robot never waits for it.
    void bridgePoll() {
        if (!bridgeBegin(F("poll"))) {
            return;
        }
        bridgePutNumber(bridgeEpoch);
        bridgePutNumber(bridgeTaken);
        bridgePutNumber(bridgeTopicCount);
        bridgeEnd();
        bridgePolledAt = millis();
        bridgeWaiting = true;
    }

    // One step of the bridge's service: what has arrived, a poll that got no
    // answer in MQTT_ANSWER_MS, and the next poll when it is due -- at once after
    // a message (more may wait), every MQTT_POLL_MS while the bridge answers (with
    // a broker or waiting for one: its `up` then reaches the board within a poll),
    // about once a second while no bridge answers.
    //
    // A poll is about 0.4 ms of work (its digits, its CRC). In a wait point that
    // is part of the wait; StartConnection(), outside any wait, leaves it to the
    // next wait point when one served within MQTT_POLL_MS, so that a pass of
    // loop() is not made longer by a poll now and then (which would shift every
    // pass after it: docs/language.md#time). A loop without waits still polls.
    void bridgeStep(bool inWait) {
#ifdef COLC_SERIAL_DRAIN
        COLC_SERIAL_DRAIN();            // Log's lost lines said, in a program that logs
#endif
        while (bridgeRead()) {
        }
        uint16_t now = millis();
        uint16_t since = now - bridgePolledAt;
        if (inWait) {
            bridgeWaitedAt = now;
        }
        if (bridgeWaiting && since >= MQTT_ANSWER_MS) {
            bridgeWaiting = false;
            // one lost answer is noise; three in a row, no bridge listening
            if (bridgeMissed < 3 && ++bridgeMissed == 3) {
                bridgeAnswering = false;
                bridgeUp = false;
            }
        }
        bool mayPoll = inWait || (uint16_t)(now - bridgeWaitedAt) >= MQTT_POLL_MS;
        if (mayPoll && !bridgeWaiting &&
            ((bridgeAnswering && (bridgeMore || since >= MQTT_POLL_MS)) || since >= 1000)) {
            bridgeMore = false;
            bridgePoll();
        }
    }

    // The wait points' step (colcServiceStep).
    void bridgeService() {
        bridgeStep(true);
    }
#line 1382 "Relay_ShieldBot1ShieldBot1.ino"

#line 1224 "<colc-library>/ArduinoShieldBot.xml"
// A whisker closes its switch to ground when it touches something.
bool pressed(uint8_t pin) {
    return digitalRead(pin) == LOW;
}
#line 1389 "Relay_ShieldBot1ShieldBot1.ino"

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
#line 1407 "Relay_ShieldBot1ShieldBot1.ino"
}

// Pick item up from the floor of room.
void PickUp(int32_t item, int32_t room) {
#line 1453 "<colc-library>/ArduinoShieldBot.xml"
    // the LED is lit while the robot carries something
    pinMode(LED_PIN, OUTPUT);
    digitalWrite(LED_PIN, HIGH);
    driveFor(SERVO_STOP_US, SERVO_STOP_US, 200);
#line 1417 "Relay_ShieldBot1ShieldBot1.ino"
}

// Put the carried item down in room.
void PutDown(int32_t item, int32_t room) {
#line 1472 "<colc-library>/ArduinoShieldBot.xml"
    pinMode(LED_PIN, OUTPUT);
    digitalWrite(LED_PIN, LOW);
    driveFor(SERVO_STOP_US, SERVO_STOP_US, 200);
#line 1426 "Relay_ShieldBot1ShieldBot1.ino"
}

// Stand still, wheels held at stop, for time milliseconds.
void Idle(int32_t time) {
#line 1322 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US, SERVO_STOP_US, time);
#line 1433 "Relay_ShieldBot1ShieldBot1.ino"
}

// Send a line of text over the USB serial port (SERIAL_BAUD baud).
template <typename ColcText0>
void Log(const ColcText0 &text) {
#line 1405 "<colc-library>/ArduinoShieldBot.xml"
    serialStart();
    colcPrintln(serialOut, text);
#line 1442 "Relay_ShieldBot1ShieldBot1.ino"
}

// Talk to colc bridge from now on: every wait point polls it for its state and the messages waiting (every MQTT_POLL_MS while a bridge answers, with a broker or without; about once a second while none answers); call it on every loop.
void StartConnection() {
#line 1352 "<colc-library>/ArduinoShieldBot.xml"
    // From now on every wait point serves the bridge too (docs/runtime.md).
    serialStart();
    UCSR0B |= _BV(RXEN0) | _BV(RXCIE0);      // the bridge's answers
    colcServiceStep = bridgeService;
    bridgeStep(false);
#line 1453 "Relay_ShieldBot1ShieldBot1.ino"
}

// Receive the messages published on topic (at most MQTT_TOPICS topics of MQTT_TOPIC_LIMIT characters).
template <typename ColcText0>
void Subscribe(ColcText0 topic) {
#line 1364 "<colc-library>/ArduinoShieldBot.xml"
    serialStart();
    if (BRIDGE_LONG_TOPICS && colcTextLength(topic) > MQTT_TOPIC_LIMIT) {
        return;
    }
    for (uint8_t i = 0; i < bridgeTopicCount; i++) {
        if (BRIDGE_ONE_TOPIC || colcTextEquals(topic, bridgeTopics[i])) {
            return;
        }
    }
    if (bridgeTopicCount == BRIDGE_TOPICS) {
        return;
    }
    bridgeTopicStore(bridgeTopics[bridgeTopicCount++], topic);
    if (bridgeUp) {
        bridgeSend(F("sub"), topic, (const char *)0);
    }
#line 1476 "Relay_ShieldBot1ShieldBot1.ino"
}

// Publish message on topic through colc bridge (which keeps it while the broker is away).
template <typename ColcText0, typename ColcText1>
void Publish(ColcText0 topic, ColcText1 message) {
#line 1388 "<colc-library>/ArduinoShieldBot.xml"
    serialStart();
    bridgeSend(F("pub"), topic, message);
#line 1485 "Relay_ShieldBot1ShieldBot1.ino"
}

// True when message has arrived on a subscribed topic; takes exactly one such message from the queue.
template <typename ColcText0>
bool ReceivedMessage(ColcText0 message) {
#line 1397 "<colc-library>/ArduinoShieldBot.xml"
    return bridgeTake(message);
#line 1493 "Relay_ShieldBot1ShieldBot1.ino"
}

// Wait time milliseconds without driving the servos.
void Delay(int32_t time) {
#line 1329 "<colc-library>/ArduinoShieldBot.xml"
    waitFor(time);
#line 1500 "Relay_ShieldBot1ShieldBot1.ino"
}

// Script Relay_ShieldBot1
uint8_t errands = 0;
uint8_t colc_team_tick = 0;
int32_t colc_team_round_1 = 0;
bool colc_team_failed_1 = false;
uint8_t colc_team_failed_by_1 = 0;
uint8_t colc_team_sent_1_1 = 0;
uint8_t colc_team_told_1_EV3_1 = 0;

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
#line 1524 "Relay_ShieldBot1ShieldBot1.ino"
    colc_team_connect();
}

void loop() {
    colc_team_serve();
    if (errands == 0) {
        colc_team_achieve_1();
        errands++;
    }
    Idle(1000);
}

void colc_team_connect() {
    StartConnection();
    Subscribe(F("colc/relay/shieldbot1"));
}

void colc_team_serve() {
    StartConnection();
    colc_team_tick += 1;
    bool colc_team_again = colc_team_tick >= 10;
    if (colc_team_again) {
        colc_team_tick = 0;
    }
    while (ReceivedMessage(colcForm(1, colc_team_round_1))) {
        colc_team_sent_1_1 = 2;
    }
    if (colc_team_again && colc_team_sent_1_1 == 1) {
        Publish(colcLiteral1, colcMade(colcLiteral2, colc_team_round_1, 0));
    }
    while (ReceivedMessage(colcForm(2, colc_team_round_1))) {
        colc_team_failed_1 = true;
        colc_team_failed_by_1 = 1;
        Publish(colcLiteral1, colcMade(colcLiteral3, colc_team_round_1, colcLiteral4));
    }
    while (ReceivedMessage(colcForm(2, colc_team_round_1 - 1))) {
        Publish(colcLiteral1, colcMade(colcLiteral3, colc_team_round_1 - 1, colcLiteral4));
    }
    while (ReceivedMessage(colcForm(3, colc_team_round_1))) {
        colc_team_told_1_EV3_1 = 2;
    }
    if (colc_team_again && colc_team_told_1_EV3_1 == 1) {
        Publish(colcLiteral1, colcMade(colcLiteral5, colc_team_round_1, 0));
    }
}

void colc_team_achieve_1() {
    colc_team_round_1 += 1;
    colc_team_failed_1 = false;
    colc_team_sent_1_1 = 0;
    colc_team_told_1_EV3_1 = 0;
    colc_team_serve();
    if (colc_team_failed_1) {
        colc_team_stop_1();
        return;
    }
    PickUp(3, 0);
    colc_team_serve();
    if (colc_team_failed_1) {
        colc_team_stop_1();
        return;
    }
    if (!GoTo(0, 1)) {
        Log(F("colc team: GoTo(hall, kitchen) failed; goal 1 given up, telling EV3_1"));
        colc_team_fail_1();
        return;
    }
    colc_team_serve();
    if (colc_team_failed_1) {
        colc_team_stop_1();
        return;
    }
    PutDown(3, 1);
    colc_team_sent_1_1 = 1;
    Publish(colcLiteral1, colcMade(colcLiteral2, colc_team_round_1, 0));
    colc_team_finish_1();
}

void colc_team_finish_1() {
    while (colc_team_sent_1_1 == 1 || colc_team_told_1_EV3_1 == 1) {
        Delay(20);
        colc_team_serve();
    }
}

void colc_team_fail_1() {
    colc_team_failed_1 = true;
    colc_team_told_1_EV3_1 = 1;
    Publish(colcLiteral1, colcMade(colcLiteral5, colc_team_round_1, 0));
    colc_team_finish_1();
}

void colc_team_stop_1() {
    if (colc_team_failed_by_1 == 1) {
        Log(F("colc team: EV3_1 failed a step; goal 1 stopped"));
    }
    colc_team_finish_1();
}
