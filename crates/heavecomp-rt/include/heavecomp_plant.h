/* heavecomp plant protocol — the datagrams between heavecomp-rt and a plant (a PLC or DAQ): the
 * layout a plant-side programmer implements. Checked against the runtime's own constants and test
 * vector by crates/heavecomp-rt/tests/plant_header.rs; docs/runtime.md explains each rule.
 *
 * UDP, one datagram per message, fixed length, little-endian, IEEE-754 doubles.
 *
 * The default, authenticated protocol: every datagram ends in a tag, the first 16 bytes of
 * HMAC-SHA256(key, every byte before the tag) (RFC 2104), under a pre-shared 32-byte key (the
 * runtime's plant.key_file: 64 hexadecimal digits; `heavecomp-rt keygen --out FILE` makes one).
 *
 * The plant's side:
 *   - EPOCH: raise it at every start (a boot counter, or the start time in seconds; it must
 *     increase). For the first 0.5 s after a start set HC_FLAG_RESTARTED and number the feedback
 *     from 0; add 1 per datagram after that (wrapping at 2^32).
 *   - Take a command only if its tag verifies and its epoch is your current one; else ignore it.
 *   - Put the valve to neutral (6 V) after 0.2 s without a valid command.
 *   - Send the load cell's tension with HC_FLAG_TENSION_VALID, and clear the flag when the
 *     reading is not valid.
 *   - While its emergency stop is pressed, set HC_FLAG_EMERGENCY_STOP (and put the valve to
 *     neutral and apply the brake yourself): the runtime holds neutral from the first feedback
 *     that says so until one that does not, then waits its usual clean time before control; its
 *     commands meanwhile have mode HC_CM_MODE_BRAKE (apply the brake, valve neutral).
 *   - A plant that relays the operator's joystick sends version 4 with HC_FLAG_OPERATOR_VALID
 *     and the pay-out speed; the runtime adds the line it commands to the heave's set-point
 *     while it controls (never while it holds).
 *   - A plant with a mode selector sends its position in every feedback (HC_MODE_*, a level,
 *     not an event); the runtime switches with its bumpless transfer (its [modes] table) and
 *     refuses constant tension without a valid tension.
 */
#ifndef HEAVECOMP_PLANT_H
#define HEAVECOMP_PLANT_H

/* The magics, in bytes 0..4 of every datagram. */
#define HC_FEEDBACK_MAGIC "HCFB"
#define HC_COMMAND_MAGIC "HCCM"

/* Feedback, plant -> runtime (authenticated: version 3, 56 bytes). */
#define HC_FEEDBACK_VERSION 3
#define HC_FEEDBACK_LEN 56
#define HC_FB_OFF_VERSION 4       /* u8 = HC_FEEDBACK_VERSION */
#define HC_FB_OFF_FLAGS 5         /* u8: HC_FLAG_* */
#define HC_FB_OFF_MODE_REQUEST 6  /* u8: the mode the operator's selector asks for, HC_MODE_* */
#define HC_FB_OFF_RESERVED 7      /* 1 byte = 0 */
#define HC_FB_OFF_EPOCH 8         /* u32 */
#define HC_FB_OFF_SEQ 12          /* u32, from 0 in each epoch */
#define HC_FB_OFF_TIME 16         /* f64: the plant's clock [s] */
#define HC_FB_OFF_POSITION 24     /* f64: the motor's encoder position [rev] */
#define HC_FB_OFF_TENSION 32      /* f64: the cable tension [N], read only with HC_FLAG_TENSION_VALID */
#define HC_FB_OFF_TAG 40          /* 16 bytes: HMAC-SHA256(key, bytes 0..40)[0..16] */
#define HC_FLAG_RESTARTED 1
#define HC_FLAG_TENSION_VALID 2
#define HC_FLAG_EMERGENCY_STOP 8  /* the e-stop is pressed: the runtime holds neutral until released */
#define HC_MODE_NONE 0            /* no request: the runtime stays in its mode */
#define HC_MODE_MANUAL 1          /* the operator's line speed only, no compensation */
#define HC_MODE_AHC 2             /* active heave compensation */
#define HC_MODE_CONSTANT_TENSION 3 /* hold the tension at the load cell's (needs HC_FLAG_TENSION_VALID) */

/* Feedback with the operator's command, for a plant that relays the joystick (authenticated:
 * version 4, 64 bytes): version 3's fields at the same offsets, then the command, then the tag. */
#define HC_FEEDBACK_V4_VERSION 4
#define HC_FEEDBACK_V4_LEN 64
#define HC_FB_OFF_OPERATOR 40     /* f64: the operator's pay-out command [m/s of line, + pays out] */
#define HC_FB4_OFF_TAG 48         /* 16 bytes: HMAC-SHA256(key, bytes 0..48)[0..16] */
#define HC_FLAG_OPERATOR_VALID 4  /* set in version 4 only */
#define HC_MAX_OPERATOR_MPS 5     /* |command| above this is refused */

/* Command, runtime -> plant (authenticated: version 2, 40 bytes). */
#define HC_COMMAND_VERSION 2
#define HC_COMMAND_LEN 40
#define HC_CM_OFF_VERSION 4       /* u8 = HC_COMMAND_VERSION */
#define HC_CM_OFF_MODE 5          /* u8: 0 control, 1 hold (the runtime holds the valve itself), 2 hold and brake */
#define HC_CM_MODE_BRAKE 2        /* the runtime holds for an emergency stop: apply the brake */
#define HC_CM_OFF_RESERVED 6      /* 2 bytes = 0 */
#define HC_CM_OFF_EPOCH 8         /* u32: the plant's epoch, echoed */
#define HC_CM_OFF_SEQ 12          /* u32 */
#define HC_CM_OFF_VALVE 16        /* f64: the valve signal [V], in [3, 9]; 6 is neutral */
#define HC_CM_OFF_TAG 24          /* 16 bytes: HMAC-SHA256(key, bytes 0..24)[0..16] */
#define HC_TAG_LEN 16
#define HC_KEY_LEN 32

/* The test vector: key 00 01 02 ... 1f (the bytes 0 to 31); feedback epoch 42, seq 7, time 1.5 s,
 * position 0.25 rev, tension 9000 N (flags 2); command epoch 42, seq 9, control, 7.5 V. */
#define HC_TEST_FEEDBACK_HEX "48434642030200002a00000007000000000000000000f83f000000000000d03f000000000094c140afaaa35f50bf5a5b9bcb3c44291d530d"
/* and version 4: the same feedback with an operator's command of 0.2 m/s (flags 6) */
#define HC_TEST_FEEDBACK_V4_HEX "48434642040600002a00000007000000000000000000f83f000000000000d03f000000000094c1409a9999999999c93ff4da3a8f6347bbf95f79d199762d236a"
#define HC_TEST_COMMAND_HEX "4843434d020000002a000000090000000000000000001e40fec8bf4e64b34d3f40e69e0f905f6364"

#endif /* HEAVECOMP_PLANT_H */
