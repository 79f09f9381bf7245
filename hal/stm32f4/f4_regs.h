/* SPDX-License-Identifier: Apache-2.0 */
/* f4_regs.h — STM32F405/F407 registers used by hal/stm32f4, and the register accessors.
 *
 * Addresses and bit fields are facts of the silicon (ST RM0090); this header is written
 * for this port and holds only what the port uses. tests/stm32f4/svd_check.py checks every
 * F4_ macro against ST's SVD (STM32F41x.svd, pinned pyocd package), by this grammar:
 *   F4_<P>_BASE         peripheral <P>'s base address
 *   F4_<P>_<R>          (F4_<P>_BASE + offset): register <R>
 *   F4_<P>_<R>_<F>      mask of field <F> (all of its bits)
 *   F4_<P>_<R>_<F>_POS  bit offset of field <F>
 *   F4_<P>_<R>_<F>_<V>  a value of field <F>, unshifted (must fit its width)
 * <P>, <R>, <F> are the SVD's names. ARMV7M_ macros are the core's (ARMv7-M Architecture
 * Reference Manual, B3.2/B3.3), not in the device SVD. F4X_ macros are device facts the
 * SVD does not break down (it gives SMPR1/2 as one 32-bit field); RM0090 13.13.4.
 *
 * All registers are 32-bit, word aligned. Every access goes through f4_reg_read() /
 * f4_reg_write() (f4_mmio.c on the MCU; a fake register file in the host tests).
 */
#ifndef F4_REGS_H
#define F4_REGS_H

#include <stdint.h>

/* ---- ARMv7-M System Control Space ------------------------------------------------ */
#define ARMV7M_SYST_CSR         0xE000E010U   /* SysTick control and status          */
#define ARMV7M_SYST_RVR         0xE000E014U   /* SysTick reload value (24 bits)      */
#define ARMV7M_SYST_CVR         0xE000E018U   /* SysTick current value               */
#define ARMV7M_SYST_CSR_ENABLE     0x00000001U
#define ARMV7M_SYST_CSR_TICKINT    0x00000002U
#define ARMV7M_SYST_CSR_CLKSOURCE  0x00000004U   /* 1 = processor clock             */
#define ARMV7M_SYST_RVR_MAX        0x00FFFFFFU
#define ARMV7M_SCB_ICSR         0xE000ED04U
#define ARMV7M_SCB_ICSR_PENDSTSET  0x04000000U   /* SysTick exception pending        */
#define ARMV7M_SCB_SHPR3        0xE000ED20U   /* SysTick priority in 31:24           */
#define ARMV7M_SCB_SHPR3_SYSTICK_MASK  0xFF000000U
#define ARMV7M_SCB_SHPR3_SYSTICK_SHIFT 24U

/* ---- RCC: reset and clock control --------------------------------------------------- */
#define F4_RCC_BASE             0x40023800U
#define F4_RCC_CR               (F4_RCC_BASE + 0x00U)
#define F4_RCC_CR_HSEON            0x00010000U
#define F4_RCC_CR_HSERDY           0x00020000U
#define F4_RCC_CR_PLLON            0x01000000U
#define F4_RCC_CR_PLLRDY           0x02000000U
#define F4_RCC_PLLCFGR          (F4_RCC_BASE + 0x04U)
#define F4_RCC_PLLCFGR_PLLM_POS    0U
#define F4_RCC_PLLCFGR_PLLN_POS    6U
#define F4_RCC_PLLCFGR_PLLP_POS    16U
#define F4_RCC_PLLCFGR_PLLSRC      0x00400000U   /* 1 = HSE, 0 = HSI                */
#define F4_RCC_PLLCFGR_PLLQ_POS    24U
#define F4_RCC_CFGR             (F4_RCC_BASE + 0x08U)
#define F4_RCC_CFGR_SW             0x00000003U
#define F4_RCC_CFGR_SW_PLL         2U
#define F4_RCC_CFGR_SWS            0x0000000CU
#define F4_RCC_CFGR_SWS_POS        2U
#define F4_RCC_CFGR_SWS_PLL        2U
#define F4_RCC_CFGR_PPRE1_POS      10U
#define F4_RCC_CFGR_PPRE1_DIV4     5U
#define F4_RCC_CFGR_PPRE2_POS      13U
#define F4_RCC_CFGR_PPRE2_DIV2     4U
#define F4_RCC_AHB1ENR          (F4_RCC_BASE + 0x30U)
#define F4_RCC_AHB1ENR_GPIOAEN     0x00000001U
#define F4_RCC_AHB1ENR_GPIOBEN     0x00000002U
#define F4_RCC_AHB1ENR_GPIOCEN     0x00000004U
#define F4_RCC_AHB1ENR_GPIODEN     0x00000008U
#define F4_RCC_AHB1ENR_DMA2EN      0x00400000U
#define F4_RCC_APB1ENR          (F4_RCC_BASE + 0x40U)
#define F4_RCC_APB1ENR_TIM2EN      0x00000001U
#define F4_RCC_APB1ENR_CAN1EN      0x02000000U
#define F4_RCC_APB1ENR_DACEN       0x20000000U
#define F4_RCC_APB2ENR          (F4_RCC_BASE + 0x44U)
#define F4_RCC_APB2ENR_ADC1EN      0x00000100U

/* ---- FLASH interface ---------------------------------------------------------------- */
#define F4_FLASH_BASE           0x40023C00U
#define F4_FLASH_ACR            (F4_FLASH_BASE + 0x00U)
#define F4_FLASH_ACR_LATENCY       0x00000007U
#define F4_FLASH_ACR_LATENCY_5WS   5U     /* 150 < HCLK <= 168 MHz at 2.7..3.6 V    */
#define F4_FLASH_ACR_PRFTEN        0x00000100U
#define F4_FLASH_ACR_ICEN          0x00000200U
#define F4_FLASH_ACR_DCEN          0x00000400U

/* ---- GPIO: analog mode (MODER field = 0b11) for the ADC inputs and DAC outputs -------- */
#define F4_GPIOA_BASE           0x40020000U
#define F4_GPIOA_MODER          (F4_GPIOA_BASE + 0x00U)
#define F4_GPIOA_MODER_MODER1      0x0000000CU   /* PA1 ADC1_IN1  LLV               */
#define F4_GPIOA_MODER_MODER2      0x00000030U   /* PA2 ADC1_IN2  RLV               */
#define F4_GPIOA_MODER_MODER3      0x000000C0U   /* PA3 ADC1_IN3  VREL_L            */
#define F4_GPIOA_MODER_MODER4      0x00000300U   /* PA4 DAC_OUT1  left driver       */
#define F4_GPIOA_MODER_MODER5      0x00000C00U   /* PA5 DAC_OUT2  right driver      */
#define F4_GPIOB_BASE           0x40020400U
#define F4_GPIOB_MODER          (F4_GPIOB_BASE + 0x00U)
#define F4_GPIOB_MODER_MODER0      0x00000003U   /* PB0 ADC1_IN8  VREL_R            */
#define F4_GPIOB_MODER_MODER1      0x0000000CU   /* PB1 ADC1_IN9  ACC_L             */
#define F4_GPIOC_BASE           0x40020800U
#define F4_GPIOC_MODER          (F4_GPIOC_BASE + 0x00U)
#define F4_GPIOC_MODER_MODER1      0x0000000CU   /* PC1 ADC1_IN11 ACC_R             */
/* GPIOD: PD0 CAN1_RX, PD1 CAN1_TX (alternate function 9; README.md pin map) */
#define F4_GPIOD_BASE           0x40020C00U
#define F4_GPIOD_MODER          (F4_GPIOD_BASE + 0x00U)
#define F4_GPIOD_MODER_MODER0      0x00000003U
#define F4_GPIOD_MODER_MODER0_POS  0U
#define F4_GPIOD_MODER_MODER0_AF   2U
#define F4_GPIOD_MODER_MODER1      0x0000000CU
#define F4_GPIOD_MODER_MODER1_POS  2U
#define F4_GPIOD_MODER_MODER1_AF   2U
#define F4_GPIOD_OSPEEDR        (F4_GPIOD_BASE + 0x08U)
#define F4_GPIOD_OSPEEDR_OSPEEDR1_POS    2U
#define F4_GPIOD_OSPEEDR_OSPEEDR1_MEDIUM 1U   /* 25 MHz class: edges well inside 1 us */
#define F4_GPIOD_AFRL           (F4_GPIOD_BASE + 0x20U)
#define F4_GPIOD_AFRL_AFRL0        0x0000000FU
#define F4_GPIOD_AFRL_AFRL0_POS    0U
#define F4_GPIOD_AFRL_AFRL0_AF9    9U
#define F4_GPIOD_AFRL_AFRL1        0x000000F0U
#define F4_GPIOD_AFRL_AFRL1_POS    4U
#define F4_GPIOD_AFRL_AFRL1_AF9    9U

/* ---- ADC1 and the ADC common block ---------------------------------------------------- */
#define F4_ADC1_BASE            0x40012000U
#define F4_ADC1_SR              (F4_ADC1_BASE + 0x00U)   /* rc_w0 flags              */
#define F4_ADC1_SR_OVR             0x00000020U
#define F4_ADC1_CR1             (F4_ADC1_BASE + 0x04U)
#define F4_ADC1_CR1_SCAN           0x00000100U
#define F4_ADC1_CR2             (F4_ADC1_BASE + 0x08U)
#define F4_ADC1_CR2_ADON           0x00000001U
#define F4_ADC1_CR2_DMA            0x00000100U
#define F4_ADC1_CR2_DDS            0x00000200U   /* DMA requests after the last one  */
#define F4_ADC1_CR2_ALIGN          0x00000800U   /* 1 = left: 12 bits in 15:4        */
#define F4_ADC1_CR2_EXTSEL_POS     24U
#define F4_ADC1_CR2_EXTSEL_TIM2_TRGO 6U
#define F4_ADC1_CR2_EXTEN_POS      28U
#define F4_ADC1_CR2_EXTEN_RISING   1U
#define F4_ADC1_SMPR1           (F4_ADC1_BASE + 0x0CU)   /* channels 10..18          */
#define F4_ADC1_SMPR2           (F4_ADC1_BASE + 0x10U)   /* channels 0..9            */
#define F4_ADC1_SQR1            (F4_ADC1_BASE + 0x2CU)
#define F4_ADC1_SQR1_L_POS         20U                   /* conversions - 1          */
#define F4_ADC1_SQR3            (F4_ADC1_BASE + 0x34U)   /* SQ1..SQ6, 5 bits each    */
#define F4_ADC1_SQR3_SQ1_POS       0U
#define F4_ADC1_SQR3_SQ2_POS       5U
#define F4_ADC1_SQR3_SQ3_POS       10U
#define F4_ADC1_SQR3_SQ4_POS       15U
#define F4_ADC1_SQR3_SQ5_POS       20U
#define F4_ADC1_SQR3_SQ6_POS       25U
#define F4_ADC1_DR              (F4_ADC1_BASE + 0x4CU)
#define F4X_ADC_SMP_BITS           3U     /* sample-time field per channel in SMPRx */
#define F4X_ADC_SMP_84_CYCLES      4U     /* 0b100                                   */
#define F4_C_ADC_BASE           0x40012300U
#define F4_C_ADC_CCR            (F4_C_ADC_BASE + 0x04U)
#define F4_C_ADC_CCR_ADCPRE_POS    16U
#define F4_C_ADC_CCR_ADCPRE_DIV4   1U

/* ---- DMA2 stream 0 (ADC1 is DMA2 stream 0 channel 0; CHSEL = 0) ------------------------ */
#define F4_DMA2_BASE            0x40026400U
#define F4_DMA2_LISR            (F4_DMA2_BASE + 0x00U)
#define F4_DMA2_LISR_FEIF0         0x00000001U
#define F4_DMA2_LISR_DMEIF0        0x00000004U
#define F4_DMA2_LISR_TEIF0         0x00000008U
#define F4_DMA2_LISR_TCIF0         0x00000020U
#define F4_DMA2_LIFCR           (F4_DMA2_BASE + 0x08U)
#define F4_DMA2_LIFCR_CFEIF0       0x00000001U
#define F4_DMA2_LIFCR_CDMEIF0      0x00000004U
#define F4_DMA2_LIFCR_CTEIF0       0x00000008U
#define F4_DMA2_LIFCR_CHTIF0       0x00000010U
#define F4_DMA2_LIFCR_CTCIF0       0x00000020U
#define F4_DMA2_S0CR            (F4_DMA2_BASE + 0x10U)
#define F4_DMA2_S0CR_EN            0x00000001U
#define F4_DMA2_S0CR_CIRC          0x00000100U
#define F4_DMA2_S0CR_MINC          0x00000400U
#define F4_DMA2_S0CR_PSIZE_POS     11U
#define F4_DMA2_S0CR_PSIZE_16BIT   1U
#define F4_DMA2_S0CR_MSIZE_POS     13U
#define F4_DMA2_S0CR_MSIZE_16BIT   1U
#define F4_DMA2_S0CR_PL_POS        16U
#define F4_DMA2_S0CR_PL_HIGH       2U
#define F4_DMA2_S0NDTR          (F4_DMA2_BASE + 0x14U)
#define F4_DMA2_S0PAR           (F4_DMA2_BASE + 0x18U)
#define F4_DMA2_S0M0AR          (F4_DMA2_BASE + 0x1CU)

/* ---- TIM2: the 1 kHz ADC trigger (TRGO on update) --------------------------------------- */
#define F4_TIM2_BASE            0x40000000U
#define F4_TIM2_CR1             (F4_TIM2_BASE + 0x00U)
#define F4_TIM2_CR1_CEN            0x00000001U
#define F4_TIM2_CR2             (F4_TIM2_BASE + 0x04U)
#define F4_TIM2_CR2_MMS_POS        4U
#define F4_TIM2_CR2_MMS_UPDATE     2U
#define F4_TIM2_EGR             (F4_TIM2_BASE + 0x14U)
#define F4_TIM2_EGR_UG             0x00000001U
#define F4_TIM2_CNT             (F4_TIM2_BASE + 0x24U)
#define F4_TIM2_PSC             (F4_TIM2_BASE + 0x28U)
#define F4_TIM2_ARR             (F4_TIM2_BASE + 0x2CU)

/* ---- DAC: the two current-driver setpoints ---------------------------------------------- */
#define F4_DAC_BASE             0x40007400U
#define F4_DAC_CR               (F4_DAC_BASE + 0x00U)
#define F4_DAC_CR_EN1              0x00000001U
#define F4_DAC_CR_BOFF1            0x00000002U   /* 1 = output buffer off            */
#define F4_DAC_CR_EN2              0x00010000U
#define F4_DAC_CR_BOFF2            0x00020000U
#define F4_DAC_DHR12R1          (F4_DAC_BASE + 0x08U)
#define F4_DAC_DHR12R1_DACC1DHR    0x00000FFFU
#define F4_DAC_DHR12R2          (F4_DAC_BASE + 0x14U)
#define F4_DAC_DHR12R2_DACC2DHR    0x00000FFFU

/* ---- bxCAN1: ECU_CONFIG in (FIFO0), ECU_STATUS and ECU_CONFIG_ACK out (RM0090 ch. 32) -- */
#define F4_CAN1_BASE            0x40006400U
#define F4_CAN1_MCR             (F4_CAN1_BASE + 0x00U)
#define F4_CAN1_MCR_INRQ           0x00000001U
#define F4_CAN1_MCR_ABOM           0x00000040U   /* automatic bus-off management     */
#define F4_CAN1_MSR             (F4_CAN1_BASE + 0x04U)
#define F4_CAN1_MSR_INAK           0x00000001U
#define F4_CAN1_MSR_SLAK           0x00000002U
#define F4_CAN1_TSR             (F4_CAN1_BASE + 0x08U)
#define F4_CAN1_TSR_TME0           0x04000000U   /* mailbox 0 empty                  */
#define F4_CAN1_TSR_TME1           0x08000000U
#define F4_CAN1_TSR_TME2           0x10000000U
#define F4_CAN1_RF0R            (F4_CAN1_BASE + 0x0CU)
#define F4_CAN1_RF0R_FMP0          0x00000003U   /* messages pending, 0..3           */
#define F4_CAN1_RF0R_FOVR0         0x00000010U   /* rc_w1                            */
#define F4_CAN1_RF0R_RFOM0         0x00000020U   /* release the output mailbox       */
#define F4_CAN1_ESR             (F4_CAN1_BASE + 0x18U)
#define F4_CAN1_ESR_EPVF           0x00000002U
#define F4_CAN1_ESR_BOFF           0x00000004U
#define F4_CAN1_BTR             (F4_CAN1_BASE + 0x1CU)
#define F4_CAN1_BTR_BRP_POS        0U            /* prescaler - 1                    */
#define F4_CAN1_BTR_TS1_POS        16U           /* BS1 - 1                          */
#define F4_CAN1_BTR_TS2_POS        20U           /* BS2 - 1                          */
#define F4_CAN1_BTR_SJW_POS        24U           /* SJW - 1                          */
#define F4_CAN1_TI0R            (F4_CAN1_BASE + 0x180U)  /* mailbox n: + n * F4X_CAN_MB_STRIDE */
#define F4_CAN1_TI0R_TXRQ          0x00000001U
#define F4_CAN1_TI0R_STID_POS      21U
#define F4_CAN1_TDT0R           (F4_CAN1_BASE + 0x184U)
#define F4_CAN1_TDT0R_DLC          0x0000000FU
#define F4_CAN1_TDL0R           (F4_CAN1_BASE + 0x188U)
#define F4_CAN1_TDH0R           (F4_CAN1_BASE + 0x18CU)
#define F4_CAN1_RI0R            (F4_CAN1_BASE + 0x1B0U)
#define F4_CAN1_RI0R_RTR           0x00000002U
#define F4_CAN1_RI0R_IDE           0x00000004U
#define F4_CAN1_RI0R_EXID_POS      3U
#define F4_CAN1_RI0R_STID_POS      21U
#define F4_CAN1_RDT0R           (F4_CAN1_BASE + 0x1B4U)
#define F4_CAN1_RDT0R_DLC          0x0000000FU
#define F4_CAN1_RDL0R           (F4_CAN1_BASE + 0x1B8U)
#define F4_CAN1_RDH0R           (F4_CAN1_BASE + 0x1BCU)
#define F4_CAN1_FMR             (F4_CAN1_BASE + 0x200U)
#define F4_CAN1_FMR_FINIT          0x00000001U
#define F4_CAN1_FM1R            (F4_CAN1_BASE + 0x204U)  /* bit n: bank n list mode  */
#define F4_CAN1_FM1R_FBM0          0x00000001U
#define F4_CAN1_FM1R_FBM1          0x00000002U
#define F4_CAN1_FS1R            (F4_CAN1_BASE + 0x20CU)  /* bit n: bank n 32-bit     */
#define F4_CAN1_FFA1R           (F4_CAN1_BASE + 0x214U)  /* bit n: bank n to FIFO1   */
#define F4_CAN1_FA1R            (F4_CAN1_BASE + 0x21CU)  /* bit n: bank n active     */
#define F4_CAN1_FA1R_FACT0         0x00000001U
#define F4_CAN1_FA1R_FACT1         0x00000002U
#define F4_CAN1_F0R1            (F4_CAN1_BASE + 0x240U)
#define F4_CAN1_F0R2            (F4_CAN1_BASE + 0x244U)
#define F4_CAN1_F1R1            (F4_CAN1_BASE + 0x248U)
#define F4_CAN1_F1R2            (F4_CAN1_BASE + 0x24CU)
#define F4X_CAN_MB_STRIDE          0x10U  /* TIxR..TDHxR of mailbox x: RM0090 32.9.5  */
/* 16-bit filter slot: STID in 15:5, RTR 4, IDE 3 (RM0090 32.7.4, figure 342) */
#define F4X_CAN_FILTER16_STID_POS  5U

/* ---- IWDG: independent watchdog (LSI, about 32 kHz) ------------------------------------- */
#define F4_IWDG_BASE            0x40003000U
#define F4_IWDG_KR              (F4_IWDG_BASE + 0x00U)
#define F4_IWDG_KR_KEY_START       0xCCCCU
#define F4_IWDG_KR_KEY_UNLOCK      0x5555U
#define F4_IWDG_KR_KEY_RELOAD      0xAAAAU
#define F4_IWDG_PR              (F4_IWDG_BASE + 0x04U)
#define F4_IWDG_PR_PR_DIV8         1U
#define F4_IWDG_RLR             (F4_IWDG_BASE + 0x08U)
#define F4_IWDG_RLR_RL             0x00000FFFU
#define F4_IWDG_SR              (F4_IWDG_BASE + 0x0CU)
#define F4_IWDG_SR_PVU             0x00000001U
#define F4_IWDG_SR_RVU             0x00000002U

/**
 * @brief  Read a 32-bit register (f4_mmio.c on the MCU; a fake register file in the tests).
 * @param[in] addr  one of the addresses above.
 * @return the register's value.
 */
uint32_t f4_reg_read(uint32_t addr);

/**
 * @brief  Write a 32-bit register.
 * @param[in] addr   one of the addresses above.
 * @param[in] value  the word to write.
 */
void f4_reg_write(uint32_t addr, uint32_t value);

/**
 * @brief  The bus address of a RAM buffer, for a DMA address register.
 * @param[in] buf  the buffer.
 * @return its address as a 32-bit bus address.
 */
uint32_t f4_ram_addr(const volatile uint16_t *buf);

/**
 * @brief  Sleep until the next interrupt (WFI; returns at once on the host).
 */
void f4_wait_for_interrupt(void);

#endif /* F4_REGS_H */
