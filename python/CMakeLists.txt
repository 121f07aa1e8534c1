# The Python module `sleight` (pybind11, numpy): build/python/sleight*.so,
# imported with PYTHONPATH=build/python. Debian's interpreter by default,
# the one python3-numpy and python3-pytest are installed for (a pyenv or
# virtualenv python3 earlier on PATH may lack them); -DPython_EXECUTABLE=...
# for another.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

# NO_EXTRAS: no link-time optimisation (minutes of linking for glue code).
pybind11_add_module(sleight_python NO_EXTRAS module.cc convert.cc render_bindings.cc data_bindings.cc pipeline_bindings.cc)
set_target_properties(sleight_python PROPERTIES OUTPUT_NAME sleight
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_compile_definitions(sleight_python PRIVATE SLEIGHT_VERSION="${PROJECT_VERSION}")
target_link_libraries(sleight_python PRIVATE sleight_eval sleight_track sleight_synth sleight_fit sleight_render sleight_models
                                             sleight_util)
# Argument conversion and glue; the libraries do the work at -O3.
sleight_glue_code(sleight_python)

if(SLEIGHT_BUILD_TESTS)
  # One CTest test for every pytest file: they share one fitted profile,
  # database and model (tests/conftest.py), made once a session.
  add_test(NAME python/pytest
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python/pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};SLEIGHT_ASSETS=${SLEIGHT_ASSET_DIR};SLEIGHT_SHARED=${PROJECT_SOURCE_DIR}/../shared;PYTHONDONTWRITEBYTECODE=1")
endif()
