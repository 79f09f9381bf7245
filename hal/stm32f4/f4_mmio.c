/* SPDX-License-Identifier: Apache-2.0 */
/* f4_mmio.c — the register accessors of hal/stm32f4 on the MCU: the only code of the port
 * that turns an integer into a pointer or back (MISRA C:2012 Rule 11.4, firmware/MISRA.md).
 * The host tests link a fake register file in place of this file. */
#include <stdint.h>
#include "f4_regs.h"

uint32_t f4_reg_read(uint32_t addr)
{
    /* MISRA Ref 11.4.1 [register access] */
    return *(const volatile uint32_t *)addr;
}

void f4_reg_write(uint32_t addr, uint32_t value)
{
    /* MISRA Ref 11.4.1 [register access] */
    *(volatile uint32_t *)addr = value;
}

uint32_t f4_ram_addr(const volatile uint16_t *buf)
{
    /* MISRA Ref 11.4.2 [DMA address] */
    return (uint32_t)buf;
}

void f4_wait_for_interrupt(void)
{
    __asm volatile ("wfi");
}
