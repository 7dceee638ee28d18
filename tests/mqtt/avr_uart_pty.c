/*
 * Test harness: runs an Arduino Uno firmware (.elf) in simavr with UART0 on a
 * pseudo-terminal, in place of the USB serial line of a real board, so that the
 * real `colc bridge` can talk to the real firmware. Every change of the servo
 * pins (digital 12 and 13 = PB4, PB5) is logged as "t_us pin level" to a file.
 *
 *   avr_uart_pty FIRMWARE.elf RUN_MS PIN_LOG      (prints "pty /dev/pts/N" first)
 *   avr_uart_pty FIRMWARE.elf RUN_MS PIN_LOG NOISE_PER_S SEED LINE_LOG
 *
 * Simulated time is paced to wall time, like a board on the table.
 *
 * With NOISE_PER_S, the line is noisy: random bytes (any value, at random times,
 * NOISE_PER_S a second on average in each direction, from SEED) are inserted into
 * what the board sends and into what it receives. LINE_LOG then gets the clean
 * lines of both directions, before the noise, as "t_us > line" (from the board)
 * and "t_us < line" (to the board), and each noise byte as "t_us ! > NN" / "! < NN".
 */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <simavr/avr_ioport.h>
#include <simavr/avr_uart.h>
#include <simavr/sim_avr.h>
#include <simavr/sim_elf.h>

static avr_t *avr;
static int master = -1;
static FILE *pins;
static int uart_ready = 1;
static avr_irq_t *uart_in;

static double noise_per_s;           /* 0: a clean line */
static unsigned long long noise_state = 88172645463325252ULL;
static FILE *line_log;

/* xorshift64: the same noise for the same seed */
static unsigned long long noise_next(void) {
    noise_state ^= noise_state << 13;
    noise_state ^= noise_state >> 7;
    noise_state ^= noise_state << 17;
    return noise_state;
}

/* the cycle of the next noise byte: exponential gaps, noise_per_s on average */
static unsigned long long noise_after(unsigned long long cycle) {
    double u = ((noise_next() >> 11) + 1.0) / 9007199254740993.0;
    return cycle + (unsigned long long)(-log(u) / noise_per_s * 16000000.0);
}

/* one direction's clean bytes, logged a line at a time */
typedef struct { char text[512]; int len; char mark; } line_buffer;
static line_buffer from_board = {.mark = '>'}, to_board = {.mark = '<'};

static void log_byte(line_buffer *b, unsigned char byte) {
    if (!line_log)
        return;
    if (byte == '\n') {
        fprintf(line_log, "%llu %c %.*s\n", (unsigned long long)(avr->cycle / 16), b->mark,
                b->len, b->text);
        b->len = 0;
    } else if (b->len < (int)sizeof b->text) {
        b->text[b->len++] = byte == '\r' ? ' ' : (char)byte;
    }
}

static void on_uart_byte(struct avr_irq_t *irq, uint32_t value, void *param) {
    unsigned char byte = (unsigned char)value;
    log_byte(&from_board, byte);
    if (write(master, &byte, 1) < 0 && errno != EAGAIN) {
        perror("write pty");
    }
}

static void on_xon(struct avr_irq_t *irq, uint32_t value, void *param) { uart_ready = 1; }
static void on_xoff(struct avr_irq_t *irq, uint32_t value, void *param) { uart_ready = 0; }

static void on_pin(struct avr_irq_t *irq, uint32_t value, void *param) {
    int pin = (int)(intptr_t)param;
    fprintf(pins, "%llu %d %u\n", (unsigned long long)(avr->cycle / 16), pin, value);
}

static double wall_ms(void) {
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    return now.tv_sec * 1000.0 + now.tv_nsec / 1e6;
}

int main(int argc, char **argv) {
    if (argc != 4 && argc != 7) {
        fprintf(stderr, "usage: %s firmware.elf run_ms pin_log [noise_per_s seed line_log]\n",
                argv[0]);
        return 2;
    }
    if (argc == 7) {
        noise_per_s = strtod(argv[4], NULL);
        noise_state ^= strtoull(argv[5], NULL, 10) * 0x9E3779B97F4A7C15ULL;
        line_log = fopen(argv[6], "w");
        setvbuf(line_log, NULL, _IOLBF, 0);
    }
    elf_firmware_t firmware;
    memset(&firmware, 0, sizeof firmware);
    if (elf_read_firmware(argv[1], &firmware) != 0) {
        fprintf(stderr, "cannot read %s\n", argv[1]);
        return 1;
    }
    avr = avr_make_mcu_by_name("atmega328p");
    avr_init(avr);
    avr_load_firmware(avr, &firmware);
    avr->frequency = 16000000;
    avr->log = 0;

    master = posix_openpt(O_RDWR | O_NOCTTY);
    grantpt(master);
    unlockpt(master);
    fcntl(master, F_SETFL, O_NONBLOCK);
    /* keep the slave open and raw, so bytes are never echoed or line-edited */
    int slave = open(ptsname(master), O_RDWR | O_NOCTTY);
    struct termios raw;
    tcgetattr(slave, &raw);
    cfmakeraw(&raw);
    tcsetattr(slave, TCSANOW, &raw);

    pins = fopen(argv[3], "w");
    setvbuf(pins, NULL, _IOLBF, 0);
    printf("pty %s\n", ptsname(master));
    fflush(stdout);

    uint32_t flags = 0;
    avr_ioctl(avr, AVR_IOCTL_UART_GET_FLAGS('0'), &flags);
    flags &= ~AVR_UART_FLAG_STDIO;   /* the bytes go to the pty, not simavr's console */
    avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT),
                            on_uart_byte, NULL);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XON),
                            on_xon, NULL);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XOFF),
                            on_xoff, NULL);
    uart_in = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ('B'), 4), on_pin,
                            (void *)(intptr_t)12);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ('B'), 5), on_pin,
                            (void *)(intptr_t)13);

    unsigned long long run_cycles = strtoull(argv[2], NULL, 10) * 16000ULL;
    double start = wall_ms();
    unsigned char inbox[256];
    int inbox_len = 0, inbox_pos = 0;
    unsigned long long noise_out_at = noise_per_s > 0 ? noise_after(0) : ~0ULL;
    unsigned long long noise_in_at = noise_per_s > 0 ? noise_after(0) : ~0ULL;
    while (avr->cycle < run_cycles) {
        for (int i = 0; i < 2000; i++) {
            int state = avr_run(avr);
            if (state == cpu_Done || state == cpu_Crashed) {
                fprintf(stderr, "firmware stopped (state %d)\n", state);
                return 1;
            }
        }
        if (inbox_pos == inbox_len) {
            ssize_t got = read(master, inbox, sizeof inbox);
            inbox_len = got > 0 ? (int)got : 0;
            inbox_pos = 0;
        }
        if (avr->cycle >= noise_out_at) {      /* a stray byte towards the bridge */
            unsigned char byte = (unsigned char)noise_next();
            if (write(master, &byte, 1) == 1)
                fprintf(line_log, "%llu ! > %02x\n", (unsigned long long)(avr->cycle / 16), byte);
            noise_out_at = noise_after(avr->cycle);
        }
        if (avr->cycle >= noise_in_at && uart_ready) {   /* and one towards the board */
            unsigned char byte = (unsigned char)noise_next();
            avr_raise_irq(uart_in, byte);
            fprintf(line_log, "%llu ! < %02x\n", (unsigned long long)(avr->cycle / 16), byte);
            noise_in_at = noise_after(avr->cycle);
        } else if (inbox_pos < inbox_len && uart_ready) {
            log_byte(&to_board, inbox[inbox_pos]);
            avr_raise_irq(uart_in, inbox[inbox_pos++]);
        }
        double simulated = avr->cycle / 16000.0;
        double ahead = simulated - (wall_ms() - start);
        if (ahead > 2.0) {
            usleep((useconds_t)(ahead * 1000));
        }
    }
    return 0;
}
