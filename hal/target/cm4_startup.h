/* SPDX-License-Identifier: Apache-2.0 */
/* cm4_startup.h — entry points of the Cortex-M4 reference image: the handlers the vector
 * table (startup_cm4.c) names, and main(). */
#ifndef CM4_STARTUP_H
#define CM4_STARTUP_H

/**
 * @brief  Reset: copy .data from flash, zero .bss (tables made by cabsusp_m4.ld), call main().
 */
void cm4_reset_handler(void);

/**
 * @brief  1 kHz tick (main.c): hal_target_tick_begin(), ecu_tick(), hal_target_tick_end().
 */
void SysTick_Handler(void);

/**
 * @brief  Board, port and ECU set-up, SysTick started, then sleep between ticks (main.c).
 * @return never returns (int only because C requires it of main).
 */
int main(void);

#endif /* CM4_STARTUP_H */
