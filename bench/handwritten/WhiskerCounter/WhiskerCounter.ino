// WhiskerAvoid with a global count of bumps and a start-up signal: the LED on pin 8
// blinks three times before the robot moves. Hand-written size reference for colc.
//
// Pins and servo timing as in WhiskerAvoid: servos 13 (left) and 12 (right),
// 1500 us stop, 1700/1300 us full speed, a pulse every 20 ms; whiskers 7 (left) and
// 5 (right), LOW when pressed.

const uint8_t LEFT_SERVO = 13;
const uint8_t RIGHT_SERVO = 12;
const uint8_t LEFT_WHISKER = 7;
const uint8_t RIGHT_WHISKER = 5;
const uint8_t LED = 8;

const unsigned int FRAME_US = 20000;
const unsigned int BACK_UP_MS = 500;
const unsigned int TURN_90_MS = 600;

// How often the robot has bumped into something since it was switched on.
unsigned int bumps = 0;

void servoFrame(unsigned int leftUs, unsigned int rightUs) {
  unsigned long start = micros();
  digitalWrite(LEFT_SERVO, HIGH);
  delayMicroseconds(leftUs);
  digitalWrite(LEFT_SERVO, LOW);
  digitalWrite(RIGHT_SERVO, HIGH);
  delayMicroseconds(rightUs);
  digitalWrite(RIGHT_SERVO, LOW);
  // Pad to a full frame: delayMicroseconds() is only exact up to 16383 us.
  while (micros() - start < FRAME_US) {
  }
}

void driveFor(unsigned int leftUs, unsigned int rightUs, unsigned int ms) {
  unsigned long start = millis();
  while (millis() - start < ms) {
    servoFrame(leftUs, rightUs);
  }
}

void setup() {
  pinMode(LEFT_WHISKER, INPUT);
  pinMode(RIGHT_WHISKER, INPUT);
  pinMode(LEFT_SERVO, OUTPUT);
  pinMode(RIGHT_SERVO, OUTPUT);
  pinMode(LED, OUTPUT);
  for (uint8_t i = 0; i < 3; i++) {
    digitalWrite(LED, HIGH);
    delay(200);
    digitalWrite(LED, LOW);
    delay(200);
  }
}

void loop() {
  bool touching = digitalRead(LEFT_WHISKER) == LOW || digitalRead(RIGHT_WHISKER) == LOW;
  if (touching) {
    bumps++;
    driveFor(1300, 1700, BACK_UP_MS);   // backward
    driveFor(1300, 1300, TURN_90_MS);   // pivot left
  } else {
    servoFrame(1700, 1300);             // forward, one frame
  }
}
