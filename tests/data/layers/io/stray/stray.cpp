// Violation 4: a folder of io that io/domains.cmake does not list.
#include <vector>
