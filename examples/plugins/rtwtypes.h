/* rtwtypes.h: the fixed-width types Simulink Embedded Coder's generated code is written in (as the
 * generated rtwtypes.h of a 64-bit host target defines them). Part of the flight_code example. */
#ifndef RTWTYPES_H
#define RTWTYPES_H

#include <stdint.h>

typedef double real_T;
typedef float real32_T;
typedef int32_t int32_T;
typedef uint8_t boolean_T;
typedef char char_T;

#ifndef true
#define true (1U)
#endif
#ifndef false
#define false (0U)
#endif

#endif /* RTWTYPES_H */
