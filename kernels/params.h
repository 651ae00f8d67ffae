/* params.h: parameter lists written once. A list is a macro LIST(VALUE, BUFFER[, GROUP]) whose entries are
 * VALUE(T, n) (a parameter passed by value), BUFFER(T, n) (a GLOBAL pointer to T) and, in kernels' lists,
 * GROUP(G, n) (the parameters G_PARAMS of a group several kernels take). From one list come a kernel's
 * signature (KERNEL_PARAMS in kernels/stages.h), a group's parameters, the arguments that pass them on and
 * the struct that holds them (below), and the host's binding (host/opencl/kernels.h), so the order is written
 * down in one place only. Each entry expands with a leading comma, and the first comma is dropped. */
#ifndef RAYTREE_PARAMS_H
#define RAYTREE_PARAMS_H

#define PARAM_VALUE_(T, n) , T n
#define PARAM_BUFFER_(T, n) , GLOBAL T* n
#define PARAM_GROUP_(G, n) , G##_PARAMS
#define PARAM_NAME_(T, n) , n
#define PARAM_FIELD_VALUE_(T, n) T n;
#define PARAM_FIELD_BUFFER_(T, n) GLOBAL T* n;
#define PARAM_ASSIGN_(T, n) s.n = n;
#define PARAMS_DROP_FIRST_(x, ...) __VA_ARGS__
#define PARAMS_EXPAND_(...) PARAMS_DROP_FIRST_(__VA_ARGS__)

/* A group's parameter declarations, the argument list that passes them on, the fields of its struct, and the
 * statements that fill a struct `s` from the parameters. */
#define GROUP_PARAMS(LIST) PARAMS_EXPAND_(LIST(PARAM_VALUE_, PARAM_BUFFER_))
#define GROUP_ARGS(LIST) PARAMS_EXPAND_(LIST(PARAM_NAME_, PARAM_NAME_))
#define GROUP_FIELDS(LIST) LIST(PARAM_FIELD_VALUE_, PARAM_FIELD_BUFFER_)
#define GROUP_ASSIGN(LIST) LIST(PARAM_ASSIGN_, PARAM_ASSIGN_)

/* A kernel's parameter declarations, from name_PARAMS (kernels/stages.h). */
#define KERNEL_PARAMS(name) PARAMS_EXPAND_(name##_PARAMS(PARAM_VALUE_, PARAM_BUFFER_, PARAM_GROUP_))

#endif /* RAYTREE_PARAMS_H */
