deixis_operator(NAME dtw_bank SRCS dtw_bank.cc DEPS deixis_gestures)
