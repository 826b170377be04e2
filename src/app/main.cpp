#include <cstdio>
int main() { std::puts("oobleck"); return 0; }
