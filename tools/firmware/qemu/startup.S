/* Reset and vector table for the mps2-an500 scenario firmware. In order:
 * the FPU on (CPACR CP10/CP11 full access, before any floating-point
 * instruction), .data copied from its load image, .bss zeroed, the unused
 * stack painted with kStackPaint (main.cpp scans it afterwards), the static
 * constructors, main(), and firmware_exit(main's result), which never
 * returns (semihosting SYS_EXIT_EXTENDED). */
  .syntax unified
  .cpu cortex-m7
  .fpu fpv5-d16
  .thumb

  .section .vectors, "a", %progbits
  .global __vectors
__vectors:
  .word __stack_top
  .word Reset_Handler
  .word Fault_Handler   /* NMI */
  .word Fault_Handler   /* HardFault */
  .word Fault_Handler   /* MemManage */
  .word Fault_Handler   /* BusFault */
  .word Fault_Handler   /* UsageFault */
  .word 0, 0, 0, 0
  .word Fault_Handler   /* SVCall */
  .word Fault_Handler   /* DebugMonitor */
  .word 0
  .word Fault_Handler   /* PendSV */
  .word SysTick_Handler

  .text
  .global Reset_Handler
  .type Reset_Handler, %function
  .thumb_func
Reset_Handler:
  ldr r0, =0xE000ED88          /* CPACR */
  ldr r1, [r0]
  orr r1, r1, #(0xF << 20)
  str r1, [r0]
  dsb
  isb
  ldr r0, =__data_load
  ldr r1, =__data_start
  ldr r2, =__data_end
1:cmp r1, r2
  bhs 2f
  ldr r3, [r0], #4
  str r3, [r1], #4
  b 1b
2:ldr r1, =__bss_start
  ldr r2, =__bss_end
  movs r3, #0
3:cmp r1, r2
  bhs 4f
  str r3, [r1], #4
  b 3b
4:ldr r1, =__stack_limit       /* paint up to the live stack pointer */
  mov r2, sp
  ldr r3, =0x5AC3A55C          /* kStackPaint in main.cpp */
5:cmp r1, r2
  bhs 6f
  str r3, [r1], #4
  b 5b
6:ldr r4, =__init_array_start
  ldr r5, =__init_array_end
7:cmp r4, r5
  bhs 8f
  ldr r0, [r4], #4
  blx r0
  b 7b
8:bl main
  bl firmware_exit
9:b 9b
  .size Reset_Handler, . - Reset_Handler

/* count_down_loop(n): exactly 2 n + 1 instructions (subs, bne per round,
 * then bx lr), the calibration of the instruction counter. */
  .global count_down_loop
  .type count_down_loop, %function
  .thumb_func
count_down_loop:
10:subs r0, r0, #1
  bne 10b
  bx lr
  .size count_down_loop, . - count_down_loop
  .ltorg
