sleight_add_library(sleight_bench
  SOURCES render_bench.cc fit_bench.cc synth_bench.cc track_bench.cc scale_bench.cc
  DEPS sleight_anim sleight_track sleight_synth sleight_fit sleight_render sleight_models sleight_util)
