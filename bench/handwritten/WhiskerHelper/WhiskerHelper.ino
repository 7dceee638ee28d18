// WhiskerAvoid written around a helper with parameters that is called from for
// loops: each manoeuvre is a number of 20 ms servo frames. Hand-written size
// reference for colc.
//
// Servos 13 (left) and 12 (right): 1500 us stop, 1700/1300 us full speed, a pulse
// every 20 ms. Whiskers 7 (left) and 5 (right), LOW when pressed.

const uint8_t LEFT_SERVO = 13;
const uint8_t RIGHT_SERVO = 12;
const uint8_t LEFT_WHISKER = 7;
const uint8_t RIGHT_WHISKER = 5;

const unsigned int FRAME_US = 20000;
const unsigned int FRAME_MS = FRAME_US / 1000;

// One pulse of `us` microseconds on a servo pin.
void servoPulse(uint8_t pin, unsigned int us) {
  digitalWrite(pin, HIGH);
  delayMicroseconds(us);
  digitalWrite(pin, LOW);
}

// One 20 ms frame for both wheels.
void servoFrame(unsigned int leftUs, unsigned int rightUs) {
  unsigned long start = micros();
  servoPulse(LEFT_SERVO, leftUs);
  servoPulse(RIGHT_SERVO, rightUs);
  // Pad to a full frame: delayMicroseconds() is only exact up to 16383 us.
  while (micros() - start < FRAME_US) {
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
    for (unsigned int i = 0; i < 500 / FRAME_MS; i++) {
      servoFrame(1300, 1700);           // backward, 500 ms
    }
    for (unsigned int i = 0; i < 600 / FRAME_MS; i++) {
      servoFrame(1300, 1300);           // pivot left about 90 degrees, 600 ms
    }
  } else {
    servoFrame(1700, 1300);             // forward, one frame
  }
}
