# End-to-end tests of the sleight binary.
sleight_add_test(tests cli_test DEPS sleight_render sleight_models sleight_util)
add_dependencies(tests_cli_test sleight)
sleight_add_test(tests letters_test DEPS sleight_render sleight_models sleight_util)
add_dependencies(tests_letters_test sleight)
sleight_add_test(tests fit_cli_test DEPS sleight_fit sleight_render sleight_models sleight_util)
add_dependencies(tests_fit_cli_test sleight)
sleight_add_test(tests synth_cli_test DEPS sleight_fit sleight_util)
add_dependencies(tests_synth_cli_test sleight)
