/* SPDX-License-Identifier: Apache-2.0 */
/* f4_startup.h — entry points of the STM32F405/F407 image: the handlers the vector table
 * (f4_startup.c) names, and f4_main(). */
#ifndef F4_STARTUP_H
#define F4_STARTUP_H

/**
 * @brief  Reset: copy .data from flash, zero .bss, call f4_main().
 */
void f4_reset_handler(void);

/**
 * @brief  1 kHz tick (main.c).
 */
void f4_systick_handler(void);

/**
 * @brief  Board and ECU set-up, then sleep between ticks; never returns (main.c). Not named
 *         main: nothing but the reset handler calls it.
 */
void f4_main(void);

#endif /* F4_STARTUP_H */
