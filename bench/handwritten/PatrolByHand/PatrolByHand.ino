// examples/Patrol.commonlang written by hand for the Shield-Bot, as the size
// reference of its generated sketch: patrol a square whose sides are zig-zags of
// four 250 ms legs with small alternating turns; on a whisker touch or an IR
// detection stop the side, back up 400 ms and pivot left 135 degrees.
// Every movement lasts exactly its time, as the script's do (docs/language.md#time),
// so the drives are timed by micros(), not counted in 20 ms servo frames.

const uint8_t LEFT_SERVO = 13;
const uint8_t RIGHT_SERVO = 12;
const uint8_t LEFT_WHISKER = 7;
const uint8_t RIGHT_WHISKER = 5;
const uint8_t LEFT_IR_LED = 9;
const uint8_t LEFT_IR_RECEIVER = 10;
const uint8_t RIGHT_IR_LED = 2;
const uint8_t RIGHT_IR_RECEIVER = 3;
const unsigned int TURN_MS_PER_DEGREE = 7;
const unsigned long FRAME_US = 20000;

long side = 0;

// One pulse to each servo, the left one first.
void servoPulses(unsigned int leftUs, unsigned int rightUs) {
  digitalWrite(LEFT_SERVO, HIGH);
  delayMicroseconds(leftUs);
  digitalWrite(LEFT_SERVO, LOW);
  digitalWrite(RIGHT_SERVO, HIGH);
  delayMicroseconds(rightUs);
  digitalWrite(RIGHT_SERVO, LOW);
}

// Both wheels at the given pulse widths for exactly ms milliseconds: a pulse pair at
// once and then every 20 ms, but none that would still be going when the time is up.
void drive(unsigned int leftUs, unsigned int rightUs, unsigned long ms) {
  unsigned long start = micros();
  unsigned long total = ms * 1000;
  unsigned long nextPulse = 0;
  unsigned long elapsed;
  while ((elapsed = micros() - start) < total) {
    if (elapsed >= nextPulse && total - elapsed > leftUs + rightUs + 20) {
      servoPulses(leftUs, rightUs);
      nextPulse += FRAME_US;
    }
  }
}

bool irDetect(uint8_t ledPin, uint8_t receiverPin) {
  pinMode(ledPin, OUTPUT);
  pinMode(receiverPin, INPUT);
  tone(ledPin, 38000, 8);
  delay(1);
  bool seen = digitalRead(receiverPin) == LOW;
  delay(1);
  return seen;
}

bool touching() {
  return digitalRead(LEFT_WHISKER) == LOW || digitalRead(RIGHT_WHISKER) == LOW;
}

bool seeing() {
  return irDetect(LEFT_IR_LED, LEFT_IR_RECEIVER) || irDetect(RIGHT_IR_LED, RIGHT_IR_RECEIVER);
}

int turnFor(int leg) {
  int angle = 10 + leg * 5;
  return angle > 30 ? 30 : angle;
}

bool zigzag(int legs, unsigned int legTime) {
  for (int leg = 0; leg < legs; leg++) {
    if (touching() || seeing()) {
      return false;
    }
    drive(1700, 1300, legTime);
    if (leg % 2 == 0) {
      drive(1300, 1300, turnFor(leg) * TURN_MS_PER_DEGREE);
    } else {
      drive(1700, 1700, turnFor(leg) * TURN_MS_PER_DEGREE);
    }
  }
  return true;
}

void setup() {
  pinMode(LEFT_WHISKER, INPUT);
  pinMode(RIGHT_WHISKER, INPUT);
  pinMode(LEFT_SERVO, OUTPUT);
  pinMode(RIGHT_SERVO, OUTPUT);
}

void loop() {
  if (zigzag(4, 250)) {
    drive(1700, 1700, 90 * TURN_MS_PER_DEGREE);
    side = (side + 1) % 4;
  } else {
    drive(1300, 1700, 400);
    drive(1300, 1300, 135 * TURN_MS_PER_DEGREE);
  }
}
