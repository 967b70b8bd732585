// The reference of the start-up benchmark: a C++ program that does nothing, linked against libc only.
int main() { return 0; }
