// examples/MyScript.commonlang written by hand for the Shield-Bot, as the size
// reference of its generated sketch: when a whisker touches something, back up for
// 500 ms and pivot left 90 degrees (630 ms at full speed); otherwise drive forward
// for 100 ms. Every movement lasts exactly its time, as the script's do
// (docs/language.md#time), so the drives are timed by micros(), not counted in
// 20 ms servo frames.
//
// Continuous-rotation servos: left on pin 13, right on pin 12; 1500 us holds a wheel
// still, 1700/1300 us turn it at full speed, one pulse per wheel every 20 ms. The
// servos face opposite ways, so "forward" is 1700 us left and 1300 us right.
// Whiskers on pins 7 (left) and 5 (right) read LOW when pressed.

const uint8_t LEFT_SERVO = 13;
const uint8_t RIGHT_SERVO = 12;
const uint8_t LEFT_WHISKER = 7;
const uint8_t RIGHT_WHISKER = 5;

const unsigned long FRAME_US = 20000;
const unsigned int TURN_MS_PER_DEGREE = 7;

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

void setup() {
  pinMode(LEFT_WHISKER, INPUT);
  pinMode(RIGHT_WHISKER, INPUT);
  pinMode(LEFT_SERVO, OUTPUT);
  pinMode(RIGHT_SERVO, OUTPUT);
}

void loop() {
  bool touching = digitalRead(LEFT_WHISKER) == LOW || digitalRead(RIGHT_WHISKER) == LOW;
  if (touching) {
    drive(1300, 1700, 500);                       // backward
    drive(1300, 1300, 90 * TURN_MS_PER_DEGREE);   // pivot left
  } else {
    drive(1700, 1300, 100);                       // forward
  }
}
