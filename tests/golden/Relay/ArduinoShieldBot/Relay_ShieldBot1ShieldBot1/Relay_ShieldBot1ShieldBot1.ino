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
void StartConnection();
void Subscribe(String topic);
void Publish(String topic, String message);
bool ReceivedMessage(String message);
void Delay(int32_t time);
void colc_team_connect();
void colc_team_serve();
void colc_team_achieve_1();
void colc_team_finish_1();
void colc_team_fail_1(String colc_team_step);
void colc_team_stop_1();

#line 64 "<colc-library>/ArduinoShieldBot.xml"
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
#line 101 "Relay_ShieldBot1ShieldBot1.ino"

#line 80 "<colc-library>/ArduinoShieldBot.xml"
// Wait ms milliseconds from the call, serving meanwhile; counted down a
// millisecond at a time from the low 16 bits of micros(), like driveFor.
void waitFor(int32_t ms) {
    uint16_t start = micros();
    while (ms > 0) {
        if ((uint16_t)((uint16_t)micros() - start) >= 1000) {
            start += 1000;
            ms--;
        } else {
            colcService();
        }
    }
}
#line 117 "Relay_ShieldBot1ShieldBot1.ino"

#line 96 "<colc-library>/ArduinoShieldBot.xml"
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
        } else {
            colcService();      // between pulses only: never inside one
        }
    }
}
#line 193 "Relay_ShieldBot1ShieldBot1.ino"

#line 172 "<colc-library>/ArduinoShieldBot.xml"
// Serial output that never stalls the robot: the core's interrupt-driven
// buffer holds 64 bytes and Serial.write() waits (87 us a byte at 115200
// baud) once it is full, so Log and the bridge's lines go into this ring of
// SERIAL_OUT_LIMIT bytes first, and the service moves them on as the core's
// buffer frees up. A line that does not fit whole is dropped whole and its
// bytes counted; the first time the ring has room again one line says how
// many were lost (reported once: a log that floods the line would
// otherwise flood it with reports).
char serialOutRing[SERIAL_OUT_LIMIT];
uint16_t serialOutHead = 0;     // the oldest byte
uint16_t serialOutCount = 0;
uint32_t serialDropped = 0;     // bytes of lines that did not fit
bool serialDropSaid = false;

void serialMove();

bool serialRoom(uint16_t bytes) {
    return SERIAL_OUT_LIMIT - serialOutCount >= bytes;
}

void serialPut(char c) {
    uint16_t at = serialOutHead + serialOutCount;
    if (at >= SERIAL_OUT_LIMIT) {
        at -= SERIAL_OUT_LIMIT;
    }
    serialOutRing[at] = c;
    serialOutCount++;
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


// Into the core's buffer, as much as it takes now.
void serialMove() {
    int room = Serial.availableForWrite();
    while (serialOutCount && room-- > 0) {
        Serial.write(serialOutRing[serialOutHead]);
        if (++serialOutHead == SERIAL_OUT_LIMIT) {
            serialOutHead = 0;
        }
        serialOutCount--;
    }
}

// The service's step: the bytes move on, and once after a loss, at the first
// wait point with room, one line says how many bytes were dropped until then.
void serialDrain() {
    serialMove();
    if (serialDropped && !serialDropSaid && serialRoom(64)) {
        serialDropSaid = true;
        char count[11];
        ultoa(serialDropped, count, 10);
        serialPutText(F("colc: serial output too fast: dropped "));
        serialPutText(count);
        serialPutText(F(" bytes\r\n"));
    }
}

// Everything held, out now (before a fault halts the board).
void serialFlush() {
    while (serialOutCount) {
        serialMove();
    }
    Serial.flush();
}
#line 273 "Relay_ShieldBot1ShieldBot1.ino"

#line 252 "<colc-library>/ArduinoShieldBot.xml"
// Log's printer: `serialOut.println(text)` prints the pieces of a concatenation
// one after the other (no String is built, backends/cpp/printable.py), and a
// line goes into the ring whole or not at all: when a byte does not fit, the
// bytes of its line so far are taken back and the rest of the line is skipped.
// (Nothing drains the ring in the middle of a line, so they are all still there.)
class SerialRing : public Print {
public:
    using Print::write;
    size_t write(uint8_t c) {
        if (skipping) {
            serialDropped++;
            skipping = c != '\n';
            return 1;
        }
        if (length == 0 && !serialRoom(64)) {
            serialMove();       // make room before a line: what fits in the core's buffer
        }
        if (!serialRoom(1)) {
            serialOutCount -= length;
            serialDropped += length + 1;
            length = 0;
            skipping = c != '\n';
            return 1;
        }
        serialPut(c);
        length = c == '\n' ? 0 : length + 1;
        if (c == '\n') {
            serialMove();       // a whole line leaves now when the core has room
        }
        return 1;
    }
    // a number's digits and a string come in one piece: one check for the room
    size_t write(const uint8_t *bytes, size_t size) {
        if (skipping || size > SERIAL_OUT_LIMIT - serialOutCount) {
            for (size_t i = 0; i < size; i++) {
                write(bytes[i]);
            }
            return size;
        }
        uint16_t at = serialOutHead + serialOutCount;
        for (size_t i = 0; i < size; i++, at++) {
            if (at >= SERIAL_OUT_LIMIT) {
                at -= SERIAL_OUT_LIMIT;
            }
            serialOutRing[at] = bytes[i];
            length = bytes[i] == '\n' ? 0 : length + 1;
        }
        serialOutCount += size;
        if (length == 0) {
            serialMove();       // a whole line leaves now when the core has room
        }
        return size;
    }
private:
    uint16_t length = 0;        // bytes of the line under way
    bool skipping = false;      // the rest of a line that did not fit
};
SerialRing serialOut;
#line 334 "Relay_ShieldBot1ShieldBot1.ino"

#line 313 "<colc-library>/ArduinoShieldBot.xml"
// Serial costs flash and RAM, so it starts only in programs that use it.
void serialStart() {
    static bool started = false;
    if (!started) {
        Serial.begin(SERIAL_BAUD);
        started = true;
        if (!colcServiceStep) {
            colcServiceStep = serialDrain;
        }
    }
}
#line 348 "Relay_ShieldBot1ShieldBot1.ino"

#line 327 "<colc-library>/ArduinoShieldBot.xml"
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
char bridgeTopics[MQTT_TOPICS][MQTT_TOPIC_LIMIT + 1];
uint8_t bridgeTopicCount = 0;
char bridgeQueue[MQTT_QUEUE_LIMIT][MQTT_PAYLOAD_LIMIT + 1];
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
uint32_t bridgePolledAt = 0;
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

void bridgePut(char c) {
    bridgeCrc = bridgeCrcAdd(bridgeCrc, c);
    bridgeSent++;
    serialPut(c);
}

void bridgePutHex(uint16_t value, int8_t digits) {
    for (int8_t shift = 4 * (digits - 1); shift >= 0; shift -= 4) {
        serialPut("0123456789ABCDEF"[(value >> shift) & 0xF]);
    }
}

void bridgePutText(const char *text) {
    while (*text) {
        bridgePut(*text++);
    }
}

void bridgePutNumber(uint16_t n) {
    char digits[6];
    uint8_t at = sizeof digits - 1;
    digits[at] = '\0';
    do {
        digits[--at] = (char)('0' + n % 10);
        n /= 10;
    } while (n);
    bridgePut(' ');
    bridgePutText(digits + at);
}

// '\\', newline, CR and '@' are escaped everywhere, a space also in topics (it ends the field).
void bridgePutEscaped(const char *text, bool topic) {
    for (; *text; text++) {
        char c = *text;
        char code = c == '\\' ? '\\' : c == '\n' ? 'n' : c == '\r' ? 'r' : c == '@' ? 'a'
                  : (c == ' ' && topic) ? 's' : 0;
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
bool bridgeBegin(const char *verb) {
    if (!serialRoom(MQTT_LINE_LIMIT + 1)) {
        serialDropped += MQTT_LINE_LIMIT + 1;
        return false;
    }
    serialPutText(F("@mqtt "));
    bridgeCrc = 0xFFFF;
    bridgeSent = 0;
    bridgePutText(verb);
    return true;
}

void bridgeEnd() {
    serialPutText(F(" *"));
    bridgePutHex(bridgeSent, 2);
    bridgePutHex(bridgeCrc, 4);
    serialPut('\n');
}

void bridgeSend(const char *verb, const char *topic, const char *payload) {
    if (!bridgeBegin(verb)) {
        return;
    }
    if (topic) {
        bridgePut(' ');
        bridgePutEscaped(topic, true);
    }
    if (payload) {
        bridgePut(' ');
        bridgePutEscaped(payload, false);
    }
    bridgeEnd();
}

// Undo the escapes in place; false for a malformed field.
bool bridgeUnescape(char *text) {
    char *out = text;
    for (char *in = text; *in; in++) {
        if (*in != '\\') {
            *out++ = *in;
            continue;
        }
        in++;
        if (*in == '\\') {
            *out++ = '\\';
        } else if (*in == 'n') {
            *out++ = '\n';
        } else if (*in == 'r') {
            *out++ = '\r';
        } else if (*in == 's') {
            *out++ = ' ';
        } else if (*in == 'a') {
            *out++ = '@';
        } else {
            return false;
        }
    }
    *out = '\0';
    return true;
}

// MQTT topic matching: '+' is one level, '#' the rest ("a/#" also matches "a").
bool bridgeMatches(const char *filter, const char *topic) {
    while (*filter) {
        if (*filter == '#') {
            return true;
        }
        if (*filter == '+') {
            while (*topic && *topic != '/') {
                topic++;
            }
            filter++;
            continue;
        }
        if (*filter != *topic) {
            return filter[0] == '/' && filter[1] == '#' && !*topic;
        }
        filter++;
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

void bridgeEnqueue(const char *payload) {
    if (strlen(payload) > MQTT_PAYLOAD_LIMIT) {
        return;
    }
    if (bridgeQueued == MQTT_QUEUE_LIMIT) {  // full: the oldest message goes
        memmove(bridgeQueue[0], bridgeQueue[1], sizeof bridgeQueue - sizeof bridgeQueue[0]);
        bridgeQueued--;
    }
    strcpy(bridgeQueue[bridgeQueued++], payload);
}

void bridgeSubscribeAll() {
    for (uint8_t i = 0; i < bridgeTopicCount; i++) {
        bridgeSend("sub", bridgeTopics[i], 0);
    }
}

// The BODY of a received line ("@mqtt BODY *LLCCCC"), or 0 when its check fails.
char *bridgeBody(char *line, uint8_t length) {
    if (length < 6 + 1 + 8 || strncmp(line, "@mqtt ", 6) != 0 || line[length - 8] != ' ' ||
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

// One answer of the bridge: "up EPOCH" (fresh: send the subscriptions again),
// "idle", "down" (no broker) or "msg NUMBER TOPIC PAYLOAD" (sent again until a
// poll says it was taken, so a repeated NUMBER is a message the board has).
void bridgeHandle(char *body) {
    bridgeAnswering = true;
    bridgeMissed = 0;
    bridgeWaiting = false;
    bridgeMore = strncmp(body, "msg ", 4) == 0;
    if (strncmp(body, "up ", 3) == 0) {
        bridgeUp = true;
        bridgeEpoch = (uint16_t)strtoul(body + 3, 0, 10);
        bridgeTaken = 0;
        bridgeSubscribeAll();
    } else if (strcmp(body, "idle") == 0) {
        bridgeUp = true;
    } else if (strcmp(body, "down") == 0) {
        bridgeUp = false;
    } else if (strncmp(body, "msg ", 4) == 0) {
        bridgeUp = true;
        char *topic;
        uint8_t number = (uint8_t)strtoul(body + 4, &topic, 10);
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
            bridgeEnqueue(payload);
        }
    }
}

// Read what has arrived; true once a whole line was handled. A line starts at
// an '@': what came before it was noise.
bool bridgeRead() {
    while (Serial.available() > 0) {
        char c = Serial.read();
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
    if (!bridgeBegin("poll")) {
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
void bridgeService() {
    serialDrain();
    while (bridgeRead()) {
    }
    uint32_t since = millis() - bridgePolledAt;
    if (bridgeWaiting && since >= MQTT_ANSWER_MS) {
        bridgeWaiting = false;
        // one lost answer is noise; three in a row, no bridge listening
        if (bridgeMissed < 3 && ++bridgeMissed == 3) {
            bridgeAnswering = false;
            bridgeUp = false;
        }
    }
    if (!bridgeWaiting && ((bridgeAnswering && (bridgeMore || since >= MQTT_POLL_MS))
                           || since >= 1000)) {
        bridgeMore = false;
        bridgePoll();
    }
    serialDrain();
}
#line 687 "Relay_ShieldBot1ShieldBot1.ino"

#line 666 "<colc-library>/ArduinoShieldBot.xml"
// A whisker closes its switch to ground when it touches something.
bool pressed(uint8_t pin) {
    return digitalRead(pin) == LOW;
}
#line 694 "Relay_ShieldBot1ShieldBot1.ino"

// Drive from room origin to room destination (a leg of a second); false when a bump on the way blocked it.
bool GoTo(int32_t origin, int32_t destination) {
#line 872 "<colc-library>/ArduinoShieldBot.xml"
    // a second forward in 20 ms slices (the servos' frame), watching the
    // whiskers: a bump means the way is blocked, so back off and report the
    // failure. The last 20 ms stop the wheels, so the leg lasts 1000 ms.
    for (int32_t driven = 0; driven < 980; driven += 20) {
        if (pressed(LEFT_WHISKER_PIN) || pressed(RIGHT_WHISKER_PIN)) {
            driveFor(SERVO_STOP_US - SERVO_SPEED_US, SERVO_STOP_US + SERVO_SPEED_US, 280);
            driveFor(SERVO_STOP_US, SERVO_STOP_US, 20);
            return false;
        }
        driveFor(SERVO_STOP_US + SERVO_SPEED_US, SERVO_STOP_US - SERVO_SPEED_US, 20);
    }
    driveFor(SERVO_STOP_US, SERVO_STOP_US, 20);
    return true;
#line 712 "Relay_ShieldBot1ShieldBot1.ino"
}

// Pick item up from the floor of room.
void PickUp(int32_t item, int32_t room) {
#line 901 "<colc-library>/ArduinoShieldBot.xml"
    // the LED is lit while the robot carries something
    pinMode(LED_PIN, OUTPUT);
    digitalWrite(LED_PIN, HIGH);
    driveFor(SERVO_STOP_US, SERVO_STOP_US, 200);
#line 722 "Relay_ShieldBot1ShieldBot1.ino"
}

// Put the carried item down in room.
void PutDown(int32_t item, int32_t room) {
#line 920 "<colc-library>/ArduinoShieldBot.xml"
    pinMode(LED_PIN, OUTPUT);
    digitalWrite(LED_PIN, LOW);
    driveFor(SERVO_STOP_US, SERVO_STOP_US, 200);
#line 731 "Relay_ShieldBot1ShieldBot1.ino"
}

// Stand still, wheels held at stop, for time milliseconds.
void Idle(int32_t time) {
#line 764 "<colc-library>/ArduinoShieldBot.xml"
    driveFor(SERVO_STOP_US, SERVO_STOP_US, time);
#line 738 "Relay_ShieldBot1ShieldBot1.ino"
}

// Send a line of text over the USB serial port (SERIAL_BAUD baud).
template <typename ColcText0>
void Log(const ColcText0 &text) {
#line 853 "<colc-library>/ArduinoShieldBot.xml"
    serialStart();
    colcPrintln(serialOut, text);
#line 747 "Relay_ShieldBot1ShieldBot1.ino"
}

// Talk to colc bridge from now on: every wait point polls it for its state and the messages waiting (every MQTT_POLL_MS while a bridge answers, with a broker or without; about once a second while none answers); call it on every loop.
void StartConnection() {
#line 794 "<colc-library>/ArduinoShieldBot.xml"
    // From now on every wait point serves the bridge too (docs/runtime.md).
    serialStart();
    colcServiceStep = bridgeService;
    bridgeService();
#line 757 "Relay_ShieldBot1ShieldBot1.ino"
}

// Receive the messages published on topic (at most MQTT_TOPICS topics of MQTT_TOPIC_LIMIT characters).
void Subscribe(String topic) {
#line 805 "<colc-library>/ArduinoShieldBot.xml"
    serialStart();
    if (topic.length() > MQTT_TOPIC_LIMIT) {
        return;
    }
    for (uint8_t i = 0; i < bridgeTopicCount; i++) {
        if (topic == bridgeTopics[i]) {
            return;
        }
    }
    if (bridgeTopicCount == MQTT_TOPICS) {
        return;
    }
    strcpy(bridgeTopics[bridgeTopicCount++], topic.c_str());
    if (bridgeUp) {
        bridgeSend("sub", topic.c_str(), 0);
    }
#line 779 "Relay_ShieldBot1ShieldBot1.ino"
}

// Publish message on topic through colc bridge (which keeps it while the broker is away).
void Publish(String topic, String message) {
#line 829 "<colc-library>/ArduinoShieldBot.xml"
    serialStart();
    bridgeSend("pub", topic.c_str(), message.c_str());
#line 787 "Relay_ShieldBot1ShieldBot1.ino"
}

// True when message has arrived on a subscribed topic; takes exactly one such message from the queue.
bool ReceivedMessage(String message) {
#line 838 "<colc-library>/ArduinoShieldBot.xml"
    for (uint8_t i = 0; i < bridgeQueued; i++) {
        if (message == bridgeQueue[i]) {
            memmove(bridgeQueue[i], bridgeQueue[i + 1], (bridgeQueued - i - 1) * sizeof bridgeQueue[0]);
            bridgeQueued--;
            return true;
        }
    }
    return false;
#line 801 "Relay_ShieldBot1ShieldBot1.ino"
}

// Wait time milliseconds without driving the servos.
void Delay(int32_t time) {
#line 771 "<colc-library>/ArduinoShieldBot.xml"
    waitFor(time);
#line 808 "Relay_ShieldBot1ShieldBot1.ino"
}

// Script Relay_ShieldBot1
int32_t errands = 0;
int32_t colc_team_tick = 0;
int32_t colc_team_round_1 = 0;
bool colc_team_failed_1 = false;
String colc_team_failed_by_1 = "";
int32_t colc_team_sent_1_1 = 0;
int32_t colc_team_told_1_EV3_1 = 0;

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
#line 832 "Relay_ShieldBot1ShieldBot1.ino"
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
    Subscribe("colc/relay/shieldbot1");
}

void colc_team_serve() {
    StartConnection();
    colc_team_tick += 1;
    bool colc_team_again = colc_team_tick >= 10;
    if (colc_team_again) {
        colc_team_tick = 0;
    }
    while (ReceivedMessage(String("g1handover1#") + colc_team_round_1 + "ok")) {
        colc_team_sent_1_1 = 2;
    }
    if (colc_team_again && colc_team_sent_1_1 == 1) {
        Publish("colc/relay/ev3_1", String("g1handover1#") + colc_team_round_1);
    }
    while (ReceivedMessage(String("g1fail:EV3_1:ShieldBot1#") + colc_team_round_1)) {
        colc_team_failed_1 = true;
        colc_team_failed_by_1 = "EV3_1";
        Publish("colc/relay/ev3_1", String("g1fail:EV3_1:ShieldBot1#") + colc_team_round_1 + "ok");
    }
    while (ReceivedMessage(String("g1fail:EV3_1:ShieldBot1#") + (colc_team_round_1 - 1))) {
        Publish("colc/relay/ev3_1", String("g1fail:EV3_1:ShieldBot1#") + (colc_team_round_1 - 1) + "ok");
    }
    while (ReceivedMessage(String("g1fail:ShieldBot1:EV3_1#") + colc_team_round_1 + "ok")) {
        colc_team_told_1_EV3_1 = 2;
    }
    if (colc_team_again && colc_team_told_1_EV3_1 == 1) {
        Publish("colc/relay/ev3_1", String("g1fail:ShieldBot1:EV3_1#") + colc_team_round_1);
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
        colc_team_fail_1("GoTo(hall, kitchen)");
        return;
    }
    colc_team_serve();
    if (colc_team_failed_1) {
        colc_team_stop_1();
        return;
    }
    PutDown(3, 1);
    colc_team_sent_1_1 = 1;
    Publish("colc/relay/ev3_1", String("g1handover1#") + colc_team_round_1);
    colc_team_finish_1();
}

void colc_team_finish_1() {
    while (colc_team_sent_1_1 == 1 || colc_team_told_1_EV3_1 == 1) {
        Delay(20);
        colc_team_serve();
    }
}

void colc_team_fail_1(String colc_team_step) {
    colc_team_failed_1 = true;
    Log(colcJoin(F("colc team: "), colcJoin(colc_team_step, F(" failed; goal 1 given up, telling EV3_1"))));
    colc_team_told_1_EV3_1 = 1;
    Publish("colc/relay/ev3_1", String("g1fail:ShieldBot1:EV3_1#") + colc_team_round_1);
    colc_team_finish_1();
}

void colc_team_stop_1() {
    Log(colcJoin(F("colc team: "), colcJoin(colc_team_failed_by_1, F(" failed a step; goal 1 stopped"))));
    colc_team_finish_1();
}
