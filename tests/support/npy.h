// The tests read .npy/.npz through the platform reader the CLI uses.
#pragma once
#include "platform/npy_file.h"
