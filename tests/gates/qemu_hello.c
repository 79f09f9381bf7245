/* SPDX-License-Identifier: Apache-2.0 */
/* qemu_hello.c — fixture of gate_qemu_runner: proves the semihosted qemu image support
 * (cmake/CabsuspQemu.cmake, hal/target/qemu/mps2_an386.ld, tools/qemu-m4-run), and as
 * qemu-hello-stm32f4.elf on the STM32F4 map (hal/stm32f4/qemu/netduinoplus2.ld).
 * Prints its arguments, echoes stdin line by line with a line count, then exits with the
 * status given by "--exit N" (default 0). Built for the Cortex-M4 only. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int s_initialised = 42;  /* .data: must read 42 (mps2: the image keeps .data in
                                 * place; STM32F4: f4_startup.c copies it from flash)   */
static int s_zeroed;            /* .bss: must read 0 (rdimon's start-up zeroes it)      */

int main(int argc, char **argv)
{
    char line[256];
    unsigned long n = 0UL;
    int status = 0;
    int i;

    printf("data=%d bss=%d argc=%d\n", s_initialised, s_zeroed, argc);
    for (i = 1; i < argc; i++) {
        printf("arg%d=%s\n", i, argv[i]);
        if ((strcmp(argv[i], "--exit") == 0) && (i + 1 < argc)) {
            status = atoi(argv[i + 1]);
        }
    }
    while (fgets(line, (int)sizeof line, stdin) != NULL) {
        n++;
        printf("%lu:%s", n, line);
    }
    printf("lines=%lu\n", n);
    return status;
}
