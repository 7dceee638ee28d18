// examples/BumpCounter.commonlang written by hand for the Shield-Bot, as the size
// reference of its generated sketch: blink the LED once and say "ready"; on a
// whisker touch count the bump, back up 300 ms, pivot 90 degrees alternately left
// and right, report the count over Serial and rest 2 s after every fifth bump;
// otherwise drive forward 100 ms. Every movement lasts exactly its time, as the
// script's do (docs/language.md#time), so the drives are timed by micros(), not
// counted in 20 ms servo frames.

const uint8_t LEFT_SERVO = 13;
const uint8_t RIGHT_SERVO = 12;
const uint8_t LEFT_WHISKER = 7;
const uint8_t RIGHT_WHISKER = 5;
const uint8_t LED = 8;
const unsigned int TURN_MS_PER_DEGREE = 7;
const unsigned long FRAME_US = 20000;

long bumps = 0;
bool turnLeftNext = true;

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

bool touching() {
  return digitalRead(LEFT_WHISKER) == LOW || digitalRead(RIGHT_WHISKER) == LOW;
}

void setup() {
  pinMode(LEFT_WHISKER, INPUT);
  pinMode(RIGHT_WHISKER, INPUT);
  pinMode(LEFT_SERVO, OUTPUT);
  pinMode(RIGHT_SERVO, OUTPUT);
  pinMode(LED, OUTPUT);
  digitalWrite(LED, HIGH);
  delay(200);
  digitalWrite(LED, LOW);
  Serial.begin(115200);
  Serial.println("ready");
}

void loop() {
  if (touching()) {
    bumps++;
    drive(1300, 1700, 300);
    if (turnLeftNext) {
      drive(1300, 1300, 90 * TURN_MS_PER_DEGREE);
    } else {
      drive(1700, 1700, 90 * TURN_MS_PER_DEGREE);
    }
    turnLeftNext = !turnLeftNext;
    Serial.print("bumps: ");
    Serial.println(bumps);
    if (bumps % 5 == 0) {
      drive(1500, 1500, 2000);
    }
  } else {
    drive(1700, 1300, 100);
  }
}
