/*
 * colc sim: run one AVR firmware in simavr for a fixed simulated time.
 *
 * colc builds this file with the system C compiler on first use (see avr.py):
 *     cc -O2 avr_harness.c -I/usr/include/simavr -lsimavr -o avr_harness
 *
 * usage: avr_harness FIRMWARE.elf MCU FREQUENCY_HZ END_CYCLE < inputs
 *
 * stdin holds the input schedule, one change a line, sorted by cycle:
 *     CYCLE PORT BIT LEVEL        e.g. "7200000 D 7 0" (pin PD7 driven low)
 * stdout gets one event a line, times in CPU cycles since reset:
 *     U CYCLE BYTE                a byte the firmware sent on UART0
 *     P CYCLE PORTBIT LEVEL       a pin the firmware changed (e.g. "P 3200 B5 1")
 *     I CYCLE PORTBIT LEVEL       a pin this harness drove from the schedule
 *     T CYCLE BYTE                a byte of the trace channel (GPIOR0, see below)
 *     END CYCLE REASON            time | done | crashed | halted
 *
 * In a fleet (`colc sim --fleet`, sim/arduino_fleet.py) a fifth argument, STEP_CYCLES,
 * makes the harness run in lockstep with the fleet's coordinator, which runs the
 * board's `colc bridge` (messaging/bridge.py) on a virtual serial line. The schedule
 * then ends with a line "GO", and the harness
 *     SYNC CYCLE                  stops at every multiple of STEP_CYCLES, and waits
 *                                 for a line "GO" (end of stdin: the run ends);
 *                                 lines "CYCLE PORT BIT LEVEL" before it add input
 *                                 changes (the fleet's arena: a whisker that touches
 *                                 a wall), due from that cycle on
 *     POLL CYCLE                  stops after each intact "@mqtt poll" line and waits
 *                                 for the bridge's answer, "R HEX" (the bytes, maybe
 *                                 none), which it sends to the board at once
 * instead of answering polls with "@mqtt down" itself.
 *
 * The trace channel: a sketch built for `colc sim` reports its metamethod calls by
 * writing bytes to GPIOR0, a general-purpose I/O register, so they cost no serial
 * time and cannot mix with what the program itself prints. A write to GPIOR1 says
 * the firmware has halted (a fault): the run ends there.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim_avr.h"
#include "sim_elf.h"
#include "sim_irq.h"
#include "sim_io.h"
#include "sim_cycle_timers.h"
#include "avr_ioport.h"
#include "avr_uart.h"
#include "avr_extint.h"

#define MAX_INPUTS 100000
#define PORTS "ABCDEFGHJKL"

typedef struct input_change {
	avr_cycle_count_t cycle;
	char port;
	int bit;
	int level;
} input_change;

static input_change inputs[MAX_INPUTS];
static int input_count, next_input;
static avr_irq_t *pin_irq[sizeof(PORTS)][8];
static int driving;           /* set while we raise an input, so it is logged as I */

/*
 * The serial line's other end: a `colc bridge` that has no broker. A board that
 * talks MQTT through the bridge (docs/mqtt.md) polls with "@mqtt poll ... *CCCC";
 * the answer "@mqtt down *CCCC" comes back at once, as from a bridge on a real USB
 * line, so the board's loop is not held up waiting for a bridge that is not there.
 * A protocol line starts at its '@' and ends with the length and the
 * CRC-16/CCITT-FALSE of the text between "@mqtt " and " *", in hex.
 */
static char uart_line[128];
static int uart_line_len;
static const char *reply;          /* bytes still to send to the firmware */
static char down_line[32];         /* "@mqtt down *LLCCCC\n" */

static unsigned crc16(const char *text, int length)
{
	unsigned crc = 0xFFFF;
	for (int i = 0; i < length; i++) {
		crc ^= (unsigned)(unsigned char)text[i] << 8;
		for (int bit = 0; bit < 8; bit++)
			crc = (crc & 0x8000 ? (crc << 1) ^ 0x1021 : crc << 1) & 0xFFFF;
	}
	return crc;
}

/* A whole, intact "@mqtt poll ..." line (without its newline)? */
static int is_poll(const char *line, int length)
{
	char check[7];
	if (length < 6 + 4 + 8 || strncmp(line, "@mqtt poll", 10) != 0 ||
	    strncmp(line + length - 8, " *", 2) != 0)
		return 0;
	snprintf(check, sizeof check, "%02X%04X", (length - 14) & 0xFF,
	         crc16(line + 6, length - 14));
	return memcmp(check, line + length - 6, 6) == 0;
}
static avr_irq_t *uart_in;
static int uart_ready = 1;
static int lockstep;                /* in a fleet: SYNC and POLL (see the top) */
static avr_cycle_count_t step_cycles, end_cycle;
static char reply_buf[512];
static volatile int time_is_up;

/* A command line from the coordinator, or 0 when it is gone. */
static int read_command(char *line, int size)
{
	if (!fgets(line, size, stdin)) {
		time_is_up = 1;
		return 0;
	}
	return 1;
}

static int hex_digit(char c)
{
	return c >= '0' && c <= '9' ? c - '0' : c >= 'A' && c <= 'F' ? c - 'A' + 10 :
	       c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
}

/* "R 406D..." -> reply_buf (unless busy: it is still being sent); the number of
 * bytes. */
static int read_reply(int busy)
{
	char line[2 * sizeof reply_buf + 8];
	int count = 0;
	if (!read_command(line, sizeof line) || line[0] != 'R')
		return 0;
	char *at = line + 1;
	while (*at == ' ')
		at++;
	while (count < (int)sizeof reply_buf - 1 && hex_digit(at[0]) >= 0 && hex_digit(at[1]) >= 0) {
		if (!busy)
			reply_buf[count] = (char)(hex_digit(at[0]) * 16 + hex_digit(at[1]));
		count++;
		at += 2;
	}
	if (!busy)
		reply_buf[count] = 0;
	return count;
}

static avr_cycle_count_t apply_inputs(avr_t *avr, avr_cycle_count_t when, void *param);
static int port_index(char port);

/* An input change the coordinator sends at a step boundary; 0 when the line is not
 * one. A change for a cycle already past is due at once. */
static int add_input(avr_t *avr, const char *line)
{
	unsigned long long cycle;
	char port;
	int bit, level;
	if (sscanf(line, "%llu %c %d %d", &cycle, &port, &bit, &level) != 4)
		return 0;
	if (input_count == MAX_INPUTS || bit < 0 || bit > 7 || port_index(port) < 0) {
		fprintf(stderr, "avr_harness: bad input change %llu %c %d\n", cycle, port, bit);
		return 1;
	}
	if (cycle < avr->cycle)
		cycle = avr->cycle;
	/* in cycle order among those still due (the schedule may hold later ones),
	 * after any change due at the same cycle */
	int at = input_count;
	while (at > next_input && inputs[at - 1].cycle > cycle)
		at--;
	memmove(&inputs[at + 1], &inputs[at], (size_t)(input_count - at) * sizeof inputs[0]);
	inputs[at] = (input_change){cycle, port, bit, level};
	input_count++;
	/* re-arm for the earliest change still due (registering again replaces the
	 * timer this callback had) */
	avr_cycle_timer_register(avr, inputs[next_input].cycle > avr->cycle ?
	                         inputs[next_input].cycle - avr->cycle : 1, apply_inputs, NULL);
	return 1;
}

static avr_cycle_count_t sync_step(avr_t *avr, avr_cycle_count_t when, void *param)
{
	char line[64];
	printf("SYNC %llu\n", (unsigned long long)when);
	fflush(stdout);
	do {
		if (!read_command(line, sizeof line))
			return 0;
	} while (add_input(avr, line));
	return when + step_cycles < end_cycle ? when + step_cycles : 0;
}

static avr_cycle_count_t send_reply(avr_t *avr, avr_cycle_count_t when, void *param)
{
	if (!reply || !*reply)
		return 0;
	if (uart_ready)
		avr_raise_irq(uart_in, (unsigned char)*reply++);
	if (!*reply) {
		reply = NULL;               /* sent: the buffer may take the next one */
		return 0;
	}
	return when + 1400;              /* about one byte time at 115200 baud */
}

static void on_uart_xon(struct avr_irq_t *irq, uint32_t value, void *param) { uart_ready = 1; }
static void on_uart_xoff(struct avr_irq_t *irq, uint32_t value, void *param) { uart_ready = 0; }

static void on_uart_byte(struct avr_irq_t *irq, uint32_t value, void *param)
{
	avr_t *avr = param;
	char c = (char)(value & 0xff);
	printf("U %llu %u\n", (unsigned long long)avr->cycle, value & 0xff);
	if (c == '@')
		uart_line_len = 0;         /* a protocol line starts here */
	if (c == '\n') {
		if (lockstep && is_poll(uart_line, uart_line_len)) {
			printf("POLL %llu\n", (unsigned long long)avr->cycle);
			fflush(stdout);
			/* the board waits for the answer before it polls again, so no answer
			 * is still being sent; if one were, the new one would be lost */
			int busy = reply && *reply;
			if (read_reply(busy) > 0 && uart_in && !busy) {
				reply = reply_buf;
				avr_cycle_timer_register(avr, 1400, send_reply, NULL);
			}
		} else if (is_poll(uart_line, uart_line_len) && uart_in && (!reply || !*reply)) {
			reply = down_line;
			avr_cycle_timer_register(avr, 1400, send_reply, NULL);
		}
		uart_line_len = 0;
	} else if (uart_line_len < (int)sizeof uart_line - 1) {
		uart_line[uart_line_len++] = c;
	}
}

static void on_pin(struct avr_irq_t *irq, uint32_t value, void *param)
{
	avr_t *avr = *(avr_t **)param;
	const char *name = (const char *)param + sizeof(avr_t *);
	printf("%c %llu %s %u\n", driving ? 'I' : 'P', (unsigned long long)avr->cycle, name,
	       value ? 1 : 0);
}

#define TRACE_REGISTER 0x3E     /* GPIOR0 in data space (I/O 0x1E) */
#define HALT_REGISTER 0x4A      /* GPIOR1 (I/O 0x2A) */
static volatile int halted;

static void on_trace_write(struct avr_t *avr, avr_io_addr_t addr, uint8_t v, void *param)
{
	avr->data[addr] = v;
	printf("T %llu %u\n", (unsigned long long)avr->cycle, v);
}

static void on_halt_write(struct avr_t *avr, avr_io_addr_t addr, uint8_t v, void *param)
{
	avr->data[addr] = v;
	halted = 1;
}

static int port_index(char port)
{
	const char *at = strchr(PORTS, port);
	return at && port ? (int)(at - PORTS) : -1;
}

/* Apply every scheduled change that is due, then wake up for the next one. */
static avr_cycle_count_t apply_inputs(avr_t *avr, avr_cycle_count_t when, void *param)
{
	while (next_input < input_count && inputs[next_input].cycle <= avr->cycle) {
		input_change *c = &inputs[next_input++];
		int p = port_index(c->port);
		if (p >= 0 && pin_irq[p][c->bit]) {
			driving = 1;
			avr_raise_irq(pin_irq[p][c->bit], c->level);
			driving = 0;
		}
	}
	if (next_input < input_count)
		return inputs[next_input].cycle;   /* absolute: simavr re-arms at that cycle */
	return 0;
}

static avr_cycle_count_t stop_now(avr_t *avr, avr_cycle_count_t when, void *param)
{
	time_is_up = 1;
	return 0;
}

/* The firmware's idle sleep must not wait for the wall clock: run flat out. */
static void no_sleep(avr_t *avr, avr_cycle_count_t how_long)
{
}

static int read_inputs(void)
{
	unsigned long long cycle;
	char port;
	int bit, level;
	while (scanf("%llu %c %d %d", &cycle, &port, &bit, &level) == 4) {
		if (input_count == MAX_INPUTS || bit < 0 || bit > 7 || port_index(port) < 0) {
			fprintf(stderr, "avr_harness: bad input change %llu %c %d\n", cycle, port, bit);
			return -1;
		}
		inputs[input_count++] = (input_change){cycle, port, bit, level};
	}
	return 0;
}

int main(int argc, char **argv)
{
	if (argc != 5 && argc != 6) {
		fprintf(stderr, "usage: %s FIRMWARE.elf MCU FREQUENCY_HZ END_CYCLE [STEP_CYCLES] "
		        "< inputs\n", argv[0]);
		return 2;
	}
	static char out_buffer[1 << 16];
	setvbuf(stdout, out_buffer, _IOFBF, sizeof(out_buffer));
	avr_cycle_count_t end = strtoull(argv[4], NULL, 10);
	end_cycle = end;
	if (argc == 6) {
		lockstep = 1;
		step_cycles = strtoull(argv[5], NULL, 10);
	}
	if (read_inputs() != 0)
		return 2;
	if (lockstep) {
		char line[16];          /* the "GO" that ends the schedule */
		if (!fgets(line, sizeof line, stdin))
			return 2;
	}

	elf_firmware_t firmware;
	memset(&firmware, 0, sizeof(firmware));
	if (elf_read_firmware(argv[1], &firmware) != 0) {
		fprintf(stderr, "avr_harness: cannot read firmware %s\n", argv[1]);
		return 3;
	}
	strncpy(firmware.mmcu, argv[2], sizeof(firmware.mmcu) - 1);
	firmware.frequency = (uint32_t)strtoul(argv[3], NULL, 10);
	avr_t *avr = avr_make_mcu_by_name(firmware.mmcu);
	if (!avr) {
		fprintf(stderr, "avr_harness: simavr does not know the MCU %s\n", firmware.mmcu);
		return 3;
	}
	avr_init(avr);
	avr_load_firmware(avr, &firmware);
	snprintf(down_line, sizeof down_line, "@mqtt down *04%04X\n", crc16("down", 4));
	avr->sleep = no_sleep;
	/* simavr re-checks a low INTn pin on every cycle while its sense control is
	 * "low level" (the reset default), even with the interrupt disabled: an output
	 * held LOW on pin 2 or 3 made runs three times slower. Edge-style triggering
	 * is the same for every sketch that does not enable a level interrupt. */
	for (int i = 0; i < EXTINT_COUNT; i++)
		avr_extint_set_strict_lvl_trig(avr, i, 0);

	/* UART0: take the bytes ourselves instead of simavr printing them. */
	uint32_t flags = 0;
	avr_ioctl(avr, AVR_IOCTL_UART_GET_FLAGS('0'), &flags);
	flags &= ~(AVR_UART_FLAG_STDIO | AVR_UART_FLAG_POLL_SLEEP);
	avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
	avr_irq_t *uart = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT);
	if (uart)
		avr_irq_register_notify(uart, on_uart_byte, avr);
	uart_in = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
	avr_irq_t *xon = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XON);
	avr_irq_t *xoff = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XOFF);
	if (xon && xoff) {
		avr_irq_register_notify(xon, on_uart_xon, NULL);
		avr_irq_register_notify(xoff, on_uart_xoff, NULL);
	}

	avr_register_io_write(avr, TRACE_REGISTER, on_trace_write, NULL);
	avr_register_io_write(avr, HALT_REGISTER, on_halt_write, NULL);

	/* Every pin of every port the MCU has; the name travels with the callback. */
	for (int p = 0; PORTS[p]; p++) {
		for (int bit = 0; bit < 8; bit++) {
			avr_irq_t *irq = avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ(PORTS[p]), bit);
			if (!irq)
				continue;
			pin_irq[p][bit] = irq;
			char *param = malloc(sizeof(avr_t *) + 4);
			*(avr_t **)param = avr;
			snprintf(param + sizeof(avr_t *), 4, "%c%d", PORTS[p], bit);
			avr_irq_register_notify(irq, on_pin, param);
		}
	}

	/* Levels due at cycle 0 (e.g. released whiskers, pulled up) hold from reset. */
	apply_inputs(avr, 0, NULL);
	if (next_input < input_count)
		avr_cycle_timer_register(avr, inputs[next_input].cycle - avr->cycle, apply_inputs, NULL);
	avr_cycle_timer_register(avr, end, stop_now, NULL);
	if (lockstep && step_cycles > 0 && step_cycles < end)
		avr_cycle_timer_register(avr, step_cycles, sync_step, NULL);

	const char *reason = "time";
	while (!time_is_up) {
		if (halted) {
			reason = "halted";
			break;
		}
		int state = avr_run(avr);
		if (state == cpu_Done) {
			reason = "done";
			break;
		}
		if (state == cpu_Crashed) {
			reason = "crashed";
			break;
		}
	}
	printf("END %llu %s\n", (unsigned long long)avr->cycle, reason);
	fflush(stdout);
	return 0;
}
