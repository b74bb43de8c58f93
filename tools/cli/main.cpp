#include <cstdio>
int main() { std::puts("handplan: under construction"); return 0; }
