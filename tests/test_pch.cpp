// Empty: carries the precompiled Catch2 header that every test reuses.
