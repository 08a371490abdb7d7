occ_test(composition_test SOURCES composition_test.cc DEPS occ_compose)
