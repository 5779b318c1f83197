// A fixture for tests/layers: an engine header that reaches up a layer. The check must reject it.
#pragma once
#include "analysis/statistics.h"
