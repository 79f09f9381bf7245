/* SPDX-License-Identifier: Apache-2.0 */
/* cm4_regs.h — register map and the only register accessors of the Cortex-M4 reference port.
 *
 * Every memory-mapped access of hal/target goes through cm4_reg_read() / cm4_reg_write()
 * below: the integer-to-pointer conversion (MISRA C:2012 Rule 11.4, advisory) happens in
 * exactly these two places, each tagged and registered in firmware/MISRA.md (Ref 11.4.1).
 * Register addresses are plain unsigned integer constants; the accessors make them
 * volatile 32-bit accesses. All registers here are 32 bits wide and word aligned.
 *
 * Two groups of registers:
 *  - ARMv7-M architectural (SysTick, SCB): the same on every Cortex-M4.
 *  - The example MCU (clock gating, ADC, DAC): an assumed, documented memory map of a
 *    generic MCU (hal/target/README.md); a port to a real MCU replaces this group and the
 *    functions of hal_target.c that use it, nothing else.
 */
#ifndef CM4_REGS_H
#define CM4_REGS_H

#include <stdint.h>

/* ---- ARMv7-M System Control Space ------------------------------------------------ */
#define CM4_SYST_CSR        0xE000E010UL   /* SysTick control and status             */
#define CM4_SYST_RVR        0xE000E014UL   /* SysTick reload value (24 bits)         */
#define CM4_SYST_CVR        0xE000E018UL   /* SysTick current value                  */
#define CM4_SYST_CSR_ENABLE     0x00000001UL   /* counter enable                     */
#define CM4_SYST_CSR_TICKINT    0x00000002UL   /* exception on reaching 0            */
#define CM4_SYST_CSR_CLKSOURCE  0x00000004UL   /* 1 = processor clock                */
#define CM4_SYST_RVR_MAX        0x00FFFFFFUL

#define CM4_SCB_ICSR        0xE000ED04UL   /* interrupt control and state            */
#define CM4_SCB_ICSR_PENDSTSET  0x04000000UL   /* SysTick exception pending          */
#define CM4_SCB_SHPR3       0xE000ED20UL   /* priorities of PendSV (23:16), SysTick (31:24) */
#define CM4_SCB_SHPR3_SYSTICK_MASK  0xFF000000UL
#define CM4_SCB_SHPR3_SYSTICK_SHIFT 24U

/* ---- Example MCU: clock gating --------------------------------------------------- */
#define EXM_SYSCTL_BASE     0x40021000UL
#define EXM_SYSCTL_PCLKEN   (EXM_SYSCTL_BASE + 0x18UL)  /* peripheral clock enable     */
#define EXM_PCLKEN_ADCEN        0x00000001UL            /* ADC clock                   */
#define EXM_PCLKEN_DACEN        0x00000002UL            /* DAC clock                   */

/* ---- Example MCU: 16-bit ADC, 6 scanned channels ---------------------------------- */
#define EXM_ADC_BASE        0x40012000UL
#define EXM_ADC_CR          (EXM_ADC_BASE + 0x00UL)     /* control                     */
#define EXM_ADC_CR_ADON         0x00000001UL            /* converter on                */
#define EXM_ADC_CR_SWSTART      0x00000002UL            /* start one scan (self-clearing) */
#define EXM_ADC_CR_LEFTALIGN    0x00000004UL            /* data left-justified in 15:0 */
#define EXM_ADC_SR          (EXM_ADC_BASE + 0x04UL)     /* status                      */
#define EXM_ADC_SR_EOC_MASK     0x0000003FUL            /* bit n: DRn holds a new conversion (write 1 to clear) */
#define EXM_ADC_SR_OVR          0x00000100UL            /* a DR was overwritten unread (w1c) */
#define EXM_ADC_CHSEL       (EXM_ADC_BASE + 0x08UL)     /* bit n: channel n in the scan */
#define EXM_ADC_SMPR        (EXM_ADC_BASE + 0x0CUL)     /* sample time, ADC clocks, 7:0 */
#define EXM_ADC_DR0         (EXM_ADC_BASE + 0x20UL)     /* data of channel 0; DRn at +4n, bits 15:0 */
#define EXM_ADC_DR_STRIDE       0x04UL
#define EXM_ADC_DR_MASK         0x0000FFFFUL
#define EXM_ADC_SMPR_DEFAULT    0x00000020UL            /* 32 ADC clocks (assumed)     */

/* ---- Example MCU: 12-bit DAC, 2 channels (current-driver setpoints) --------------- */
#define EXM_DAC_BASE        0x40007400UL
#define EXM_DAC_CR          (EXM_DAC_BASE + 0x00UL)     /* control                     */
#define EXM_DAC_CR_EN1          0x00000001UL            /* channel 1 (left) enable     */
#define EXM_DAC_CR_EN2          0x00010000UL            /* channel 2 (right) enable    */
#define EXM_DAC_DHR1        (EXM_DAC_BASE + 0x08UL)     /* channel 1 data, 11:0 right aligned */
#define EXM_DAC_DHR2        (EXM_DAC_BASE + 0x14UL)     /* channel 2 data, 11:0 right aligned */
#define EXM_DAC_CODE_MAX        4095U

/**
 * @brief  Read a 32-bit register.
 * @param[in] addr  one of the addresses above.
 * @return the register's value.
 */
static inline uint32_t cm4_reg_read(uint32_t addr)
{
    /* MISRA Ref 11.4.1 [register access] */
    return *(const volatile uint32_t *)addr;
}

/**
 * @brief  Write a 32-bit register.
 * @param[in] addr   one of the addresses above.
 * @param[in] value  the word to write.
 */
static inline void cm4_reg_write(uint32_t addr, uint32_t value)
{
    /* MISRA Ref 11.4.1 [register access] */
    *(volatile uint32_t *)addr = value;
}

/**
 * @brief  Sleep until the next interrupt (Thumb WFI).
 */
static inline void cm4_wait_for_interrupt(void)
{
    __asm volatile ("wfi");
}

#endif /* CM4_REGS_H */
