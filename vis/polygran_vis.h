// polygran_vis: every figure of polygran, rendered off screen (no display).
// See docs/figures.md.
#pragma once

#include "vis/animation.h"         // render_animation, encode_mp4
#include "vis/figure.h"            // FigureOptions, Figure, save_png
#include "vis/frame.h"             // FrameData, load_frame, read_series
#include "vis/offscreen_context.h" // OffscreenCanvas, probe_offscreen_gl
#include "vis/palette.h"           // Okabe-Ito and viridis
#include "vis/plots.h"             // read_csv, plot_* (paper Figs. 3, 6, 7, 9, 10, 11)
#include "vis/scenes.h"            // render_layers, render_field, render_force_chains,
                                   // render_clogging, render_crater
