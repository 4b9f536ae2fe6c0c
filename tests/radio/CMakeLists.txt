uabs_add_test(test_radio SOURCES test_channel.cpp test_packets.cpp LIBS uabs_radio)
