// examples/Messages.commonlang's Follower written by hand for the Shield-Bot, as the
// size reference of its generated sketch: on the message "go" drive forward 500 ms,
// light the LED and answer "done"; on "TurnRight" pivot right 90 degrees, put the
// LED out and answer "done"; look again every 20 ms. Messages come and go through
// `colc bridge` on the serial line, in its protocol (docs/mqtt.md, "Line protocol"):
// the board polls every 20 ms while the bridge answers, also while it drives, and
// never waits for an answer. Every movement lasts exactly its time, as the script's
// do (docs/language.md#time).

const uint8_t LEFT_SERVO = 13;
const uint8_t RIGHT_SERVO = 12;
const uint8_t LED = 8;
const uint16_t TURN_MS_PER_DEGREE = 7;

// the bridge's limits on ShieldBot1 (docs/mqtt.md)
const uint8_t LINE_LIMIT = 108;
const uint8_t QUEUE_LIMIT = 4;
const uint8_t PAYLOAD_LIMIT = 32;
const uint8_t TOPIC_LIMIT = 31;
const uint16_t POLL_MS = 20;
const uint16_t ANSWER_MS = 50;
const uint8_t POLL_BYTES = 37;      // the longest poll line

const char TOPIC[] PROGMEM = "fleet/follower";
const char ANSWER_TOPIC[] PROGMEM = "fleet/coordinator";

// What the queue holds: the two payloads this robot acts on, and any other (which
// keeps its place: when the queue is full the oldest message goes).
enum Payload : uint8_t { OTHER, GO, TURN_RIGHT };

char line[LINE_LIMIT + 1];
uint8_t lineLength;
bool inLine, overflow;
uint8_t queue[QUEUE_LIMIT];
uint8_t queued;
bool subscribed, up, answering, waiting, more;
uint8_t missed;
uint16_t epoch;
uint8_t taken;
uint16_t polledAt;                  // low 16 bits of millis(): polls are < 65 s apart
uint16_t waitedAt;                  // when a wait last served

uint16_t crcAdd(uint16_t crc, char c) {
  crc ^= (uint16_t)(uint8_t)c << 8;
  for (uint8_t bit = 0; bit < 8; bit++) {
    crc = crc & 0x8000 ? (crc << 1) ^ 0x1021 : crc << 1;
  }
  return crc;
}

// ----- lines to the bridge: "@mqtt BODY *LLCCCC" ------------------------------------

uint16_t crc;
uint8_t bodyLength;

void put(char c) {
  crc = crcAdd(crc, c);
  bodyLength++;
  Serial.write(c);
}

void putFlash(const char *text) {
  for (char c; (c = pgm_read_byte(text)); text++) {
    put(c);
  }
}

void putNumber(uint16_t n) {
  char digits[6];
  put(' ');
  utoa(n, digits, 10);
  for (char *d = digits; *d; d++) {
    put(*d);
  }
}

void begin(const char *verb) {
  Serial.print(F("@mqtt "));
  crc = 0xFFFF;
  bodyLength = 0;
  putFlash(verb);
}

void end() {
  Serial.print(F(" *"));
  const char *hex = PSTR("0123456789ABCDEF");
  Serial.write(pgm_read_byte(hex + (bodyLength >> 4)));
  Serial.write(pgm_read_byte(hex + (bodyLength & 15)));
  for (int8_t shift = 12; shift >= 0; shift -= 4) {
    Serial.write(pgm_read_byte(hex + ((crc >> shift) & 15)));
  }
  Serial.write('\n');
}

// (the topics and payloads of this robot have nothing to escape)
void send(const char *verb, const char *topic, const char *payload) {
  begin(verb);
  put(' ');
  putFlash(topic);
  if (payload) {
    put(' ');
    putFlash(payload);
  }
  end();
}

// A poll goes out only when the core's buffer has room for it, so it never waits.
void poll() {
  if (Serial.availableForWrite() < POLL_BYTES) {
    return;
  }
  begin(PSTR("poll"));
  putNumber(epoch);
  putNumber(taken);
  putNumber(subscribed);
  end();
  polledAt = millis();
  waiting = true;
}

// ----- lines from the bridge --------------------------------------------------------

// The BODY of a line whose length and CRC check, or 0.
char *body() {
  if (lineLength < 15 || strncmp_P(line, PSTR("@mqtt "), 6) != 0 ||
      line[lineLength - 8] != ' ' || line[lineLength - 7] != '*') {
    return 0;
  }
  uint16_t sum = 0xFFFF;
  for (uint8_t i = 6; i < lineLength - 8; i++) {
    sum = crcAdd(sum, line[i]);
  }
  uint32_t check = 0;                       // LL and CCCC, upper-case hex
  for (uint8_t i = lineLength - 6; i < lineLength; i++) {
    char c = line[i];
    uint8_t digit = c >= '0' && c <= '9' ? c - '0' : c >= 'A' && c <= 'F' ? c - 'A' + 10 : 16;
    if (digit > 15) {
      return 0;
    }
    check = check << 4 | digit;
  }
  if (check != ((uint32_t)(lineLength - 14) << 16 | sum)) {
    return 0;
  }
  line[lineLength - 8] = '\0';
  return line + 6;
}

// Undo the escapes in place; false for a malformed field.
bool unescape(char *text) {
  char *out = text;
  for (char *in = text; *in; in++) {
    char c = *in;
    if (c == '\\') {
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

void enqueue(const char *payload) {
  if (strlen(payload) > PAYLOAD_LIMIT) {
    return;
  }
  if (queued == QUEUE_LIMIT) {
    memmove(queue, queue + 1, --queued);
  }
  queue[queued++] = strcmp_P(payload, PSTR("go")) == 0 ? GO
                    : strcmp_P(payload, PSTR("TurnRight")) == 0 ? TURN_RIGHT : OTHER;
}

// The decimal number at `at`, which is left after its digits.
uint16_t number(char *&at) {
  uint16_t n = 0;
  while (*at >= '0' && *at <= '9') {
    n = n * 10 + (*at++ - '0');
  }
  return n;
}

void handle(char *text) {
  answering = true;
  missed = 0;
  waiting = false;
  more = strncmp_P(text, PSTR("msg "), 4) == 0;
  if (strncmp_P(text, PSTR("up "), 3) == 0) {
    up = true;
    char *at = text + 3;
    epoch = number(at);
    taken = 0;
    if (subscribed) {
      send(PSTR("sub"), TOPIC, 0);
    }
  } else if (strcmp_P(text, PSTR("idle")) == 0) {
    up = true;
  } else if (strcmp_P(text, PSTR("down")) == 0) {
    up = false;
  } else if (more) {
    up = true;
    char *topic = text + 4;
    uint8_t n = number(topic);
    if (n == taken || *topic != ' ') {
      return;
    }
    taken = n;
    char *payload = strchr(++topic, ' ');
    if (!payload) {
      return;
    }
    *payload++ = '\0';
    if (unescape(topic) && unescape(payload) && strcmp_P(topic, TOPIC) == 0) {
      enqueue(payload);
    }
  }
}

// Every whole line that has arrived; a line starts at its '@'.
void read() {
  while (Serial.available() > 0) {
    char c = Serial.read();
    if (c == '@') {
      inLine = true;
      overflow = false;
      lineLength = 0;
    }
    if (!inLine || c == '\r') {
      continue;
    }
    if (c == '\n') {
      inLine = false;
      line[lineLength] = '\0';
      char *text = overflow ? 0 : body();
      if (text) {
        handle(text);
      }
    } else if (lineLength < LINE_LIMIT) {
      line[lineLength++] = c;
    } else {
      overflow = true;
    }
  }
}

// What must go on while the robot drives or waits: the bridge's answers, and the
// next poll when it is due (at once after a message, every 20 ms while the bridge
// answers, about once a second while it does not). Outside a wait a poll (0.4 ms
// of work) is left to the next wait when one served lately, so that it never
// makes a pass of loop() longer.
void service(bool inWait) {
  read();
  uint16_t now = millis();
  uint16_t since = now - polledAt;
  if (inWait) {
    waitedAt = now;
  }
  if (waiting && since >= ANSWER_MS) {
    waiting = false;
    if (missed < 3 && ++missed == 3) {
      answering = false;
      up = false;
    }
  }
  if ((inWait || (uint16_t)(now - waitedAt) >= POLL_MS) && !waiting &&
      ((answering && (more || since >= POLL_MS)) || since >= 1000)) {
    more = false;
    poll();
  }
}

bool received(Payload payload) {
  for (uint8_t i = 0; i < queued; i++) {
    if (queue[i] == payload) {
      memmove(queue + i, queue + i + 1, --queued - i);
      return true;
    }
  }
  return false;
}

// ----- the robot ---------------------------------------------------------------------

// Both servo pulses at once, each ended at its width.
void pulses(uint16_t leftUs, uint16_t rightUs) {
  uint16_t rise = micros();
  digitalWrite(LEFT_SERVO, HIGH);
  digitalWrite(RIGHT_SERVO, HIGH);
  for (uint8_t high = 3; high;) {
    uint16_t width = (uint16_t)micros() - rise;
    if ((high & 1) && width >= leftUs) {
      digitalWrite(LEFT_SERVO, LOW);
      high &= ~1;
    }
    if ((high & 2) && width >= rightUs) {
      digitalWrite(RIGHT_SERVO, LOW);
      high &= ~2;
    }
  }
}

// Both wheels at the given pulse widths for exactly ms milliseconds: a pulse pair at
// once and then every 20 ms, none that would still be going when the time is up,
// and the bridge served between them.
void drive(uint16_t leftUs, uint16_t rightUs, uint32_t ms) {
  uint32_t start = micros(), total = ms * 1000, next = 0, elapsed;
  uint16_t pair = max(leftUs, rightUs) + 40;
  while ((elapsed = micros() - start) < total) {
    if (elapsed >= next && total - elapsed >= pair) {
      pulses(leftUs, rightUs);
      next += 20000;
    } else if (total - elapsed > 1000) {
      service(true);                // not in the last millisecond: it ends on time
    }
  }
}

void wait(uint16_t ms) {
  uint32_t start = micros(), total = ms * 1000UL, elapsed;
  while ((elapsed = micros() - start) < total) {
    if (total - elapsed > 1000) {
      service(true);
    }
  }
}

void setup() {
  pinMode(LEFT_SERVO, OUTPUT);
  pinMode(RIGHT_SERVO, OUTPUT);
  pinMode(LED, OUTPUT);
  Serial.begin(115200);
  service(false);
  subscribed = true;                // sent with the bridge's first "up"
}

void loop() {
  service(false);
  if (received(GO)) {
    drive(1700, 1300, 500);
    digitalWrite(LED, HIGH);
    send(PSTR("pub"), ANSWER_TOPIC, PSTR("done"));
  }
  if (received(TURN_RIGHT)) {
    drive(1700, 1700, 90 * TURN_MS_PER_DEGREE);
    digitalWrite(LED, LOW);
    send(PSTR("pub"), ANSWER_TOPIC, PSTR("done"));
  }
  wait(20);
}
