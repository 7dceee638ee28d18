// Whisker obstacle avoidance for the Parallax BOE Shield-Bot, written by hand as the
// size reference for colc's generated firmware.
//
// Continuous-rotation servos: left on pin 13, right on pin 12; 1500 us holds a wheel
// still, 1700/1300 us turn it at full speed, one pulse per wheel every 20 ms. The
// servos face opposite ways, so "forward" is 1700 us left and 1300 us right.
// Whiskers on pins 7 (left) and 5 (right) read LOW when pressed (the board has
// pull-up resistors). On a touch it backs up for 500 ms and pivots left about 90
// degrees (600 ms at full speed); otherwise it drives forward.

const uint8_t LEFT_SERVO = 13;
const uint8_t RIGHT_SERVO = 12;
const uint8_t LEFT_WHISKER = 7;
const uint8_t RIGHT_WHISKER = 5;

const unsigned int FRAME_US = 20000;
const unsigned int BACK_UP_MS = 500;
const unsigned int TURN_90_MS = 600;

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
}

void loop() {
  bool touching = digitalRead(LEFT_WHISKER) == LOW || digitalRead(RIGHT_WHISKER) == LOW;
  if (touching) {
    driveFor(1300, 1700, BACK_UP_MS);   // backward
    driveFor(1300, 1300, TURN_90_MS);   // pivot left
  } else {
    servoFrame(1700, 1300);             // forward, one frame
  }
}
