deixis_operator(NAME speech_input SRCS speech_input.cc DEPS deixis_speech)
