// The tests read .npy/.npz through the platform reader the CLI uses.
#pragma once
#include "apps/egopose/npy_file.h"
