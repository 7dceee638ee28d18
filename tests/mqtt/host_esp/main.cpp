// STAND-IN for the ESP8266 core's runtime on the host -- not the real core. It
// exists because no ESP toolchain is packaged here (see Arduino.h for the
// clock and pin model). It defines the Arduino calls, Serial and WiFi, and
// main(): setup() once, then loop() until COLC_HOST_RUN_MS milliseconds of wall
// time have passed (default 10000) or the file COLC_HOST_STOP_FILE exists; the
// exit status is 0 then. With COLC_HOST_REAL_TIME=1 the sketch's clock is the
// wall clock: delay() and delayMicroseconds() really wait and micros() costs
// nothing, so that timeouts and backoff waits take as long as on a board (the
// network fault tests).
#include <sched.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "Arduino.h"
#include "ESP8266WiFi.h"

HostSerial Serial;
ESP8266WiFiClass WiFi;

// What one micros() call costs on the sketch's clock: busy-wait loops on
// micros() (the servo frames) then take a few thousand turns, not millions.
static const uint64_t MICROS_COST_US = 5;

static uint64_t wall_start_us;
static uint64_t wall_read_us;      // the wall clock at the last read
static uint64_t skipped_us;        // time spent in delay() and delayMicroseconds()
static bool real_time;             // COLC_HOST_REAL_TIME: no time is skipped
static FILE *pin_log;
static bool low_pins[256];

static uint64_t wall_us() {
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    return (uint64_t)now.tv_sec * 1000000u + (uint64_t)now.tv_nsec / 1000u - wall_start_us;
}

static uint64_t clock_us() { return wall_read_us + skipped_us; }

static void read_wall_clock() { wall_read_us = wall_us(); }

uint32_t micros() {
    read_wall_clock();
    if (!real_time) {
        skipped_us += MICROS_COST_US;
    }
    return (uint32_t)clock_us();
}

uint32_t millis() {
    read_wall_clock();
    return (uint32_t)(clock_us() / 1000u);
}

void delay(unsigned long ms) {
    if (real_time) {
        struct timespec wait = {(time_t)(ms / 1000), (long)(ms % 1000) * 1000000L};
        nanosleep(&wait, NULL);
    } else {
        skipped_us += (uint64_t)ms * 1000u;
    }
    read_wall_clock();
}

void delayMicroseconds(unsigned int us) {
    if (real_time) {
        uint64_t end = wall_us() + us;
        while (wall_us() < end) {
        }
    } else {
        skipped_us += us;
    }
}

void yield() {}

static bool ntp_asked;
static uint32_t ntp_asked_at;

void configTime(int, int, const char *server1, const char *, const char *) {
    ntp_asked = true;
    ntp_asked_at = millis();
    fprintf(stderr, "stand-in: configTime(\"%s\") at t=%lu ms\n", server1 ? server1 : "",
            (unsigned long)ntp_asked_at);
}

time_t host_time(time_t *out) {
    const char *wait = getenv("COLC_HOST_NTP_MS");
    time_t now = (time)(nullptr);       // the C library's (no macro)
    if (wait != nullptr && (!ntp_asked || millis() - ntp_asked_at < strtoul(wait, NULL, 10))) {
        now = (time_t)(millis() / 1000);      // an unset clock: 1970
    }
    if (out != nullptr) {
        *out = now;
    }
    return now;
}

static unsigned int random_state;

void randomSeed(unsigned long seed) {
    if (seed != 0) {
        random_state = (unsigned int)seed;
    }
}

long random(long howbig) {
    return howbig <= 0 ? 0 : (long)(rand_r(&random_state) % howbig);
}

long random(long howsmall, long howbig) {
    return howsmall >= howbig ? howsmall : howsmall + random(howbig - howsmall);
}

void pinMode(uint8_t, uint8_t) {}

void digitalWrite(uint8_t pin, uint8_t level) {
    if (pin_log != NULL) {
        fprintf(pin_log, "%.3f %u %u\n", clock_us() / 1000.0, (unsigned)pin, level ? 1u : 0u);
    }
}

int digitalRead(uint8_t pin) { return low_pins[pin] ? LOW : HIGH; }

static unsigned long env_number(const char *name, unsigned long otherwise) {
    const char *text = getenv(name);
    return text && *text ? strtoul(text, NULL, 10) : otherwise;
}

int main() {
    wall_start_us = 0;
    wall_start_us = wall_us();
    setvbuf(stdout, NULL, _IOLBF, 0);      // a test watches Serial while the robot runs
    const char *log_path = getenv("COLC_HOST_PIN_LOG");
    if (log_path != NULL && *log_path) {
        pin_log = fopen(log_path, "w");
        if (pin_log == NULL) {
            perror(log_path);
            return 2;
        }
    }
    const char *low = getenv("COLC_HOST_LOW_PINS");
    for (const char *p = low; p && *p;) {
        char *end;
        unsigned long pin = strtoul(p, &end, 10);
        if (end == p || pin > 255) {
            fprintf(stderr, "stand-in: bad COLC_HOST_LOW_PINS '%s'\n", low);
            return 2;
        }
        low_pins[pin] = true;
        p = *end == ',' ? end + 1 : end;
    }
    real_time = env_number("COLC_HOST_REAL_TIME", 0) != 0;
    random_state = (unsigned int)env_number("COLC_HOST_RANDOM_SEED",
                                            (unsigned long)getpid() ^ (unsigned long)wall_start_us);
    unsigned long run_ms = env_number("COLC_HOST_RUN_MS", 10000);
    const char *stop_file = getenv("COLC_HOST_STOP_FILE");
    struct stat info;

    setup();
    unsigned long loops = 0;
    while (wall_us() / 1000u < run_ms && !(stop_file && stat(stop_file, &info) == 0)) {
        loop();
        loops++;
        sched_yield();    // the ESP core lets its WiFi stack run after each loop()
    }
    fflush(stdout);
    fprintf(stderr, "stand-in: stopped after %lu loops, %lu ms on the sketch's clock\n", loops,
            (unsigned long)millis());
    if (pin_log != NULL) {
        fclose(pin_log);
    }
    return 0;
}
