// examples/Relay.commonlang's part for the Shield-Bot (the team program colc makes
// for it: Relay_ShieldBot1) written by hand, as the size reference of its generated
// sketch: pick the cup up in the hall (LED on, 200 ms), drive to the kitchen (a
// second forward in 20 ms legs, backing off 280 ms if a whisker touches on the way),
// put the cup down (LED off, 200 ms), and hand it over to the EV3 with the team's
// protocol: "g1handover1#R" (R the goal's round) until the EV3 answers
// "g1handover1#Rok", sent again every tenth look; a failure on either side is told
// ("g1fail:FROM:TO#R") and acknowledged ("...ok") the same way, and a failed step is
// logged. Look for messages at every step and every 20 ms while waiting; stand still
// from then on. Messages come and go through `colc bridge` on the serial line, in its
// protocol (docs/mqtt.md, "Line protocol"): the board polls every 20 ms while the
// bridge answers, also while it drives, and never waits for an answer. Every
// movement lasts exactly its time, as the script's do (docs/language.md#time).

const uint8_t LEFT_SERVO = 13;
const uint8_t RIGHT_SERVO = 12;
const uint8_t LEFT_WHISKER = 7;
const uint8_t RIGHT_WHISKER = 5;
const uint8_t LED = 8;

// the bridge's limits on ShieldBot1 (docs/mqtt.md)
const uint8_t LINE_LIMIT = 108;
const uint8_t QUEUE_LIMIT = 4;
const uint8_t PAYLOAD_LIMIT = 32;
const uint8_t TOPIC_LIMIT = 31;
const uint16_t POLL_MS = 20;
const uint16_t ANSWER_MS = 50;
const uint8_t POLL_BYTES = 37;      // the longest poll line

const char TOPIC[] PROGMEM = "colc/relay/shieldbot1";
const char EV3_TOPIC[] PROGMEM = "colc/relay/ev3_1";

// What the queue holds: the team's messages for this robot, each with its round,
// and any other payload as OTHER (which keeps its place: when the queue is full the
// oldest message goes).
enum Payload : uint8_t { OTHER, HANDED_OVER, EV3_FAILED, FAILURE_HEARD };
struct Message {
  Payload what;
  int32_t round;
};

char line[LINE_LIMIT + 1];
uint8_t lineLength;
bool inLine, overflow;
Message queue[QUEUE_LIMIT];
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

// A team message to the EV3: PREFIX then the round, "ok" for an answer.
void tell(const char *prefix, int32_t round, bool ok) {
  begin(PSTR("pub"));
  put(' ');
  putFlash(EV3_TOPIC);
  put(' ');
  putFlash(prefix);
  char digits[12];
  ltoa(round, digits, 10);
  for (char *d = digits; *d; d++) {
    put(*d);
  }
  if (ok) {
    putFlash(PSTR("ok"));
  }
  end();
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

// A team message: PREFIX#ROUND, then "ok" for an answer.
Message parse(const char *payload) {
  static const char HANDOVER[] PROGMEM = "g1handover1#";
  static const char FROM_EV3[] PROGMEM = "g1fail:EV3_1:ShieldBot1#";
  static const char TO_EV3[] PROGMEM = "g1fail:ShieldBot1:EV3_1#";
  const char *const prefixes[] = {HANDOVER, FROM_EV3, TO_EV3};
  const Payload kinds[] = {HANDED_OVER, EV3_FAILED, FAILURE_HEARD};
  for (uint8_t i = 0; i < 3; i++) {
    size_t length = strlen_P(prefixes[i]);
    if (strncmp_P(payload, prefixes[i], length) != 0) {
      continue;
    }
    const char *at = payload + length;
    bool negative = *at == '-';
    at += negative;
    if (*at < '0' || *at > '9') {
      break;
    }
    int32_t round = 0;
    while (*at >= '0' && *at <= '9') {
      round = round * 10 + (*at++ - '0');
    }
    bool ok = strcmp_P(at, PSTR("ok")) == 0;
    // the answers this robot waits for end in "ok", the EV3's failure does not
    if ((kinds[i] == EV3_FAILED) == ok || (!ok && *at)) {
      break;
    }
    return {kinds[i], negative ? -round : round};
  }
  return {OTHER, 0};
}

void enqueue(const char *payload) {
  if (strlen(payload) > PAYLOAD_LIMIT) {
    return;
  }
  if (queued == QUEUE_LIMIT) {
    memmove(queue, queue + 1, --queued * sizeof queue[0]);
  }
  queue[queued++] = parse(payload);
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

bool received(Payload what, int32_t round) {
  for (uint8_t i = 0; i < queued; i++) {
    if (queue[i].what == what && queue[i].round == round) {
      memmove(queue + i, queue + i + 1, (--queued - i) * sizeof queue[0]);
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

bool touching() {
  return digitalRead(LEFT_WHISKER) == LOW || digitalRead(RIGHT_WHISKER) == LOW;
}

// From one room to the next: a second forward in 20 ms legs, watching the whiskers
// (a bump: back off and give up), the last 20 ms standing.
bool goTo() {
  for (uint16_t driven = 0; driven < 980; driven += 20) {
    if (touching()) {
      drive(1300, 1700, 280);
      drive(1500, 1500, 20);
      return false;
    }
    drive(1700, 1300, 20);
  }
  drive(1500, 1500, 20);
  return true;
}

const char HANDOVER[] PROGMEM = "g1handover1#";
const char FROM_EV3[] PROGMEM = "g1fail:EV3_1:ShieldBot1#";
const char TO_EV3[] PROGMEM = "g1fail:ShieldBot1:EV3_1#";

bool done;                        // the errand is run once
uint8_t tick;                     // looks since the last repeat
int32_t goalRound;
bool failed, ev3Failed;
uint8_t handing, telling;         // 0 not yet, 1 sent and waiting, 2 answered

// A look at the team's messages: answers, the EV3's failure, and every tenth look
// a repeat of what is not answered yet.
void serve() {
  service(false);
  bool again = ++tick >= 10;
  if (again) {
    tick = 0;
  }
  while (received(HANDED_OVER, goalRound)) {
    handing = 2;
  }
  if (again && handing == 1) {
    tell(HANDOVER, goalRound, false);
  }
  while (received(EV3_FAILED, goalRound)) {
    failed = ev3Failed = true;
    tell(FROM_EV3, goalRound, true);
  }
  while (received(EV3_FAILED, goalRound - 1)) {
    tell(FROM_EV3, goalRound - 1, true);
  }
  while (received(FAILURE_HEARD, goalRound)) {
    telling = 2;
  }
  if (again && telling == 1) {
    tell(TO_EV3, goalRound, false);
  }
}

void finish() {
  while (handing == 1 || telling == 1) {
    wait(20);
    serve();
  }
}

void errand() {
  goalRound++;
  failed = false;
  handing = telling = 0;
  serve();
  if (!failed) {
    digitalWrite(LED, HIGH);          // the cup picked up in the hall
    drive(1500, 1500, 200);
    serve();
  }
  if (!failed) {
    if (!goTo()) {                    // to the kitchen
      failed = true;
      Serial.println(F("colc team: GoTo(hall, kitchen) failed; goal 1 given up, telling EV3_1"));
      telling = 1;
      tell(TO_EV3, goalRound, false);
      finish();
      return;
    }
    serve();
  }
  if (failed) {
    Serial.print(F("colc team: "));
    Serial.print(ev3Failed ? F("EV3_1") : F(""));
    Serial.println(F(" failed a step; goal 1 stopped"));
    finish();
    return;
  }
  digitalWrite(LED, LOW);             // the cup put down
  drive(1500, 1500, 200);
  handing = 1;
  tell(HANDOVER, goalRound, false);
  finish();
}

void setup() {
  pinMode(LEFT_WHISKER, INPUT);
  pinMode(RIGHT_WHISKER, INPUT);
  pinMode(LEFT_SERVO, OUTPUT);
  pinMode(RIGHT_SERVO, OUTPUT);
  pinMode(LED, OUTPUT);
  Serial.begin(115200);
  service(false);
  subscribed = true;                // sent with the bridge's first "up"
}

void loop() {
  serve();
  if (!done) {
    errand();
    done = true;
  }
  drive(1500, 1500, 1000);
}
