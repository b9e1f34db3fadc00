/* Text on the ATmega2560's USART0, which simavr prints: what the AVR mains of
 * bench.avr_targets write their results with. */
#ifndef AVR_USART_H
#define AVR_USART_H

#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <stdint.h>

/* Transmit only, at the fastest rate (simavr does not care). */
static inline void usart_start(void) {
  UBRR0 = 0;
  UCSR0B = (1 << TXEN0);
}

static inline void put(char c) {
  while (!(UCSR0A & (1 << UDRE0))) {
  }
  UDR0 = c;
}

static inline void put_text(const char* text) {
  while (*text) put(*text++);
}

static inline void put_hex(uint32_t bits) {
  static const char digits[] = "0123456789abcdef";
  for (int8_t k = 7; k >= 0; --k) put(digits[(bits >> (4 * k)) & 0xFu]);
}

static inline void put_decimal(uint32_t value) {
  char digits[11];
  uint8_t n = 0;
  do {
    digits[n++] = (char)('0' + value % 10u);
    value /= 10u;
  } while (value != 0u);
  while (n > 0) put(digits[--n]);
}

static inline void halt(void) {
  cli();
  sleep_cpu(); /* simavr ends the run: sleeping with interrupts off */
}

#endif /* AVR_USART_H */
