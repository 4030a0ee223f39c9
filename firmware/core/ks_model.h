/* Constant robot description: joint tree, limits and end-effector frames.
 * Instances are generated from URDF by tools/urdfgen into build/; never edited by hand. */
#ifndef KS_MODEL_H
#define KS_MODEL_H

#include <stdint.h>

#define KS_MAX_JOINTS 24   /* movable joints per robot */
#define KS_MAX_EES 4       /* end-effectors per robot */
#define KS_MAX_SEGMENTS (2 * KS_MAX_EES) /* a tree with N leaves has at most 2N-1 segments, +1 for EE-less joints */

typedef enum { KS_JOINT_REVOLUTE = 0, KS_JOINT_PRISMATIC = 1 } ks_joint_type;

/* Rigid transform: rotation r (row-major 3x3) then translation p (m). */
typedef struct {
    float r[9];
    float p[3];
} ks_frame;

typedef struct {
    int8_t parent;        /* index of the parent joint, -1 when attached to the base; parent < own index */
    uint8_t type;         /* ks_joint_type */
    ks_frame origin;      /* parent joint frame -> this joint's frame at zero position */
    float axis[3];        /* unit motion axis in this joint's frame */
    float lower, upper;   /* position limits (rad or m) */
    float max_velocity;   /* speed limit (rad/s or m/s) */
} ks_joint;

typedef struct {
    int8_t parent;        /* joint that carries the end-effector, -1 for the base */
    ks_frame offset;      /* parent joint frame -> end-effector frame */
} ks_ee;

struct ks_kin; /* ks_kin.h */

/* A robot's kinematics specialised by urdfgen (straight-line code in build/gen): the results of ks_fk and
 * ks_task_jacobian (ks_kin.h) on its own model, to float rounding. */
typedef struct {
    void (*fk)(const float *theta, struct ks_kin *k);
    void (*task_jacobian)(const struct ks_kin *k, float inv_len, float jw[][KS_MAX_JOINTS]);
} ks_kin_ops;

typedef struct {
    const char *name;
    uint8_t n_joints;
    uint8_t n_ees;
    uint8_t task_dim;     /* 3: planar (x, y, rotation about z); 6: spatial */
    ks_joint joints[KS_MAX_JOINTS];
    ks_ee ees[KS_MAX_EES];
    const char *joint_names[KS_MAX_JOINTS];
    const char *ee_names[KS_MAX_EES];
    const ks_kin_ops *kin; /* specialised kinematics, NULL: the generic ones (a copy whose geometry is edited must clear it) */
} ks_model;

#endif
