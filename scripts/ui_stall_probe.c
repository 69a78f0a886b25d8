/* How long the editor's UI thread goes without handling input: an LD_PRELOAD shim over GLFW's
 * event calls. It times every stretch from the return of one glfwPollEvents/glfwWaitEvents* to the
 * entry of the next (the work between two looks at the event queue: a frame, or a sweep that
 * holds the thread) and the gaps between glfwSwapBuffers calls, and prints at exit, on stderr:
 *   ui_stall busy_max_ms=.. busy_p50_ms=.. swaps=.. swap_gap_max_ms=.. stretches=.. top=MS@SWAP,...
 * top: the five longest stretches, each with the number of frames swapped before it began (so the
 * start-up frames, 0 to a few, can be told from later ones).
 * Waiting inside glfwWaitEventsTimeout is not busy time (the window answers input there).
 * Build: cc -O2 -shared -fPIC scripts/ui_stall_probe.c -o build/ui_stall_probe.so -ldl
 * Use:   LD_PRELOAD=$PWD/build/ui_stall_probe.so xvfb-run -a ... plab edit ...
 * Measures a binary as built, with no change to it (main's and a branch's alike). */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

typedef struct GLFWwindow GLFWwindow;

static double now_ms(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

#define MAX_STRETCHES 200000
static double stretches[MAX_STRETCHES];
static int stretch_swaps[MAX_STRETCHES];
static int stretch_count = 0;
static double last_return = -1.0, last_swap = -1.0, swap_gap_max = 0.0;
static int swaps = 0, swaps_at_return = 0;

static void enter_events(void) {
    if (last_return >= 0.0 && stretch_count < MAX_STRETCHES) {
        stretch_swaps[stretch_count] = swaps_at_return;
        stretches[stretch_count++] = now_ms() - last_return;
    }
}
static void leave_events(void) {
    last_return = now_ms();
    swaps_at_return = swaps;
}

void glfwPollEvents(void) {
    static void (*real)(void);
    if (!real) real = (void (*)(void))dlsym(RTLD_NEXT, "glfwPollEvents");
    enter_events();
    real();
    leave_events();
}
void glfwWaitEvents(void) {
    static void (*real)(void);
    if (!real) real = (void (*)(void))dlsym(RTLD_NEXT, "glfwWaitEvents");
    enter_events();
    real();
    leave_events();
}
void glfwWaitEventsTimeout(double timeout) {
    static void (*real)(double);
    if (!real) real = (void (*)(double))dlsym(RTLD_NEXT, "glfwWaitEventsTimeout");
    enter_events();
    real(timeout);
    leave_events();
}
void glfwSwapBuffers(GLFWwindow* w) {
    static void (*real)(GLFWwindow*);
    if (!real) real = (void (*)(GLFWwindow*))dlsym(RTLD_NEXT, "glfwSwapBuffers");
    real(w);
    const double t = now_ms();
    if (last_swap >= 0.0 && t - last_swap > swap_gap_max) swap_gap_max = t - last_swap;
    last_swap = t;
    ++swaps;
}

static int by_value(const void* a, const void* b) {
    const double x = *(const double*)a, y = *(const double*)b;
    return (x > y) - (x < y);
}

__attribute__((destructor)) static void report(void) {
    if (stretch_count == 0) return;
    char top[256] = "";
    size_t used = 0;
    for (int k = 0; k < 5 && k < stretch_count; ++k) {  /* the five longest, by selection */
        int best = -1;
        for (int i = 0; i < stretch_count; ++i)
            if (stretches[i] >= 0.0 && (best < 0 || stretches[i] > stretches[best])) best = i;
        used += (size_t)snprintf(top + used, sizeof top - used, "%s%.0f@%d", k ? "," : "", stretches[best],
                                 stretch_swaps[best]);
        stretches[best] = -1.0 - stretches[best]; /* marked; restored below */
    }
    for (int i = 0; i < stretch_count; ++i)
        if (stretches[i] < 0.0) stretches[i] = -1.0 - stretches[i];
    qsort(stretches, (size_t)stretch_count, sizeof(double), by_value);
    fprintf(stderr, "ui_stall busy_max_ms=%.1f busy_p50_ms=%.1f swaps=%d swap_gap_max_ms=%.1f stretches=%d top=%s\n",
            stretches[stretch_count - 1], stretches[stretch_count / 2], swaps, swap_gap_max, stretch_count, top);
}
