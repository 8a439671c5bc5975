# Speech synthesis (espeak-ng) and yes/no recognition (PocketSphinx): what the speech_input
# operator, actuation (the robot speaking) and the simulator's users (their answers) share.
# Debian's pocketsphinx.pc names /usr/include/sphinxbase, which the package does not install (its
# headers are under the multiarch folder), so the paths are found here instead.
find_path(POCKETSPHINX_INCLUDE pocketsphinx.h PATH_SUFFIXES pocketsphinx REQUIRED)
find_path(SPHINXBASE_INCLUDE cmd_ln.h PATHS /usr/include/${CMAKE_LIBRARY_ARCHITECTURE}/sphinxbase
          PATH_SUFFIXES sphinxbase REQUIRED)
find_library(POCKETSPHINX_LIB pocketsphinx REQUIRED)
find_library(SPHINXBASE_LIB sphinxbase REQUIRED)

find_library(PULSE_LIB pulse REQUIRED)  # libpulse-dev: the microphone (microphone.h)
add_library(deixis_speech STATIC speech.cc voice_activity.cc microphone.cc)
target_include_directories(deixis_speech PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(deixis_speech SYSTEM PRIVATE ${POCKETSPHINX_INCLUDE} ${SPHINXBASE_INCLUDE}
                           ${SPHINXBASE_INCLUDE}/..)
target_link_libraries(deixis_speech PUBLIC fmt::fmt PRIVATE ${POCKETSPHINX_LIB} ${SPHINXBASE_LIB} ${PULSE_LIB})
