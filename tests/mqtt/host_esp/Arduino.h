// STAND-IN for the ESP8266 Arduino core on the host -- not the real core.
//
// No ESP toolchain is packaged on these machines, so tests/mqtt/test_esp_host.py
// compiles the sketch colc generates for the ESP8266ShieldBot robot kind with the
// host g++ (-x c++ -include Arduino.h -I tests/mqtt/host_esp) against this header,
// ESP8266WiFi.h and PubSubClient.h (backed by libmosquitto), and runs it against a
// real mosquitto broker. It provides only what that kind's sketches use.
//
// Time: the clock is the wall clock since start plus all the time the sketch
// spent in delay() and delayMicroseconds(), which return at once, so a robot's
// loop runs fast. The wall clock is read only by millis(), micros() and delay(),
// and each micros() call costs 5 us: code between two reads takes no time, which
// makes servo pulses (digitalWrite HIGH, delayMicroseconds, LOW) exactly as wide
// as the sketch asked and lets busy-wait loops on micros() end quickly. The
// sketch's clock therefore runs ahead of the wall clock, a hundred or more
// times faster while the robot drives.
//
// Pins: every digitalWrite is logged as a line "t_ms pin level" (t_ms with three
// decimals) to the file named by COLC_HOST_PIN_LOG. digitalRead gives LOW for the
// pins listed in COLC_HOST_LOW_PINS (e.g. "5,4": both whiskers pressed), HIGH
// for the others. Serial writes to stdout. main.cpp has the definitions and the
// runner (setup(), then loop() until COLC_HOST_RUN_MS or COLC_HOST_STOP_FILE).
#ifndef COLC_HOST_ESP_ARDUINO_STAND_IN_H
#define COLC_HOST_ESP_ARDUINO_STAND_IN_H

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <string>

typedef bool boolean;
typedef uint8_t byte;

#define HIGH 1
#define LOW 0
#define INPUT 0
#define OUTPUT 1
#define INPUT_PULLUP 2
#define LED_BUILTIN 2
#define F(text) (text)

void pinMode(uint8_t pin, uint8_t mode);
void digitalWrite(uint8_t pin, uint8_t level);
int digitalRead(uint8_t pin);
void delay(unsigned long ms);
void delayMicroseconds(unsigned int us);
// 32 bits wide, as on the ESP8266, so that the sketch's wrap-around arithmetic
// (micros() - start) behaves as on the board
uint32_t millis();
uint32_t micros();
void yield();
// The core's random numbers (the ESP8266 reads its hardware generator unless
// randomSeed() was called); here seeded from the process id and the clock, or
// from COLC_HOST_RANDOM_SEED when set.
long random(long howbig);
long random(long howsmall, long howbig);
void randomSeed(unsigned long seed);

// SNTP: configTime() notes its call on stderr, and the sketch's time() is the
// host's clock, which is set. With COLC_HOST_NTP_MS=N it is the board's before SNTP
// has answered instead: seconds since 1970 counted from the start, until N ms
// after configTime() (never, without a call). The macro puts host_time() in the
// sketch's place of the C library's time().
void configTime(int timezone_sec, int daylightOffset_sec, const char *server1,
                const char *server2 = nullptr, const char *server3 = nullptr);
time_t host_time(time_t *out);
#define time(out) host_time(out)

class String {
public:
    String() {}
    String(const char *text) : text_(text ? text : "") {}
    String(const String &other) : text_(other.text_) {}
    String(char c) : text_(1, c) {}
    String(int value) : text_(std::to_string(value)) {}
    String(unsigned int value) : text_(std::to_string(value)) {}
    String(long value) : text_(std::to_string(value)) {}
    String(unsigned long value) : text_(std::to_string(value)) {}

    String &operator=(const String &other) { text_ = other.text_; return *this; }
    String &operator=(const char *text) { text_ = text ? text : ""; return *this; }

    String &operator+=(const String &other) { text_ += other.text_; return *this; }
    String &operator+=(const char *text) { text_ += text; return *this; }
    String &operator+=(char c) { text_ += c; return *this; }
    String &operator+=(int value) { text_ += std::to_string(value); return *this; }
    String &operator+=(unsigned int value) { text_ += std::to_string(value); return *this; }
    String &operator+=(long value) { text_ += std::to_string(value); return *this; }
    String &operator+=(unsigned long value) { text_ += std::to_string(value); return *this; }

    bool operator==(const String &other) const { return text_ == other.text_; }
    bool operator==(const char *text) const { return text_ == text; }
    bool operator!=(const String &other) const { return text_ != other.text_; }
    bool operator!=(const char *text) const { return text_ != text; }

    unsigned int length() const { return text_.size(); }
    const char *c_str() const { return text_.c_str(); }

private:
    std::string text_;
};

template <typename T>
inline String operator+(const String &left, const T &right) {
    String sum(left);
    sum += right;
    return sum;
}

inline String operator+(const char *left, const String &right) {
    String sum(left);
    sum += right;
    return sum;
}

class Print;

// What Print::print(const Printable &) prints: an object that prints itself.
class Printable {
public:
    virtual size_t printTo(Print &out) const = 0;
};

// The overloads of the core's Print that sketches use, all through write(); lines
// end with "\r\n" like the real core's println.
class Print {
public:
    virtual size_t write(uint8_t c) = 0;
    size_t print(const String &text) { return print(text.c_str()); }
    size_t print(const char *text) {
        size_t n = 0;
        while (*text) {
            n += write((uint8_t)*text++);
        }
        return n;
    }
    size_t print(char c) { return write((uint8_t)c); }
    size_t print(int value) { return printf("%d", value); }
    size_t print(unsigned int value) { return printf("%u", value); }
    size_t print(long value) { return printf("%ld", value); }
    size_t print(unsigned long value) { return printf("%lu", value); }
    size_t print(const Printable &value) { return value.printTo(*this); }
    size_t println() { return print("\r\n"); }
    template <typename T>
    size_t println(const T &value) { size_t n = print(value); return n + println(); }
    size_t printf(const char *format, ...) __attribute__((format(printf, 2, 3))) {
        char text[256];
        va_list args;
        va_start(args, format);
        int n = vsnprintf(text, sizeof(text), format, args);
        va_end(args);
        return n < 0 ? 0 : print(text);
    }
};

// Serial on stdout.
class HostSerial : public Print {
public:
    void begin(unsigned long) {}
    size_t write(uint8_t c) override { return fputc(c, stdout) == EOF ? 0 : 1; }
};

extern HostSerial Serial;

void setup();
void loop();

#endif
