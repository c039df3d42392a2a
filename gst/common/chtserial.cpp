// SPDX-License-Identifier: LGPL-2.1-or-later
// Serial line set-up shared by the elements (see chtserial.h).

#include "chtserial.h"

#include <cerrno>
#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

namespace chtserial
{

namespace
{

struct BaudRate {
    unsigned rate;
    speed_t speed;
};

constexpr BaudRate kBaudRates[] = {
    {1200, B1200},
    {2400, B2400},
    {4800, B4800},
    {9600, B9600},
    {19200, B19200},
    {38400, B38400},
    {57600, B57600},
    {115200, B115200},
    {230400, B230400},
    {460800, B460800},
    {921600, B921600},
};

const BaudRate *findBaud(unsigned rate)
{
    for (const BaudRate &b : kBaudRates)
        if (b.rate == rate)
            return &b;
    return nullptr;
}

int failClosing(int fd, const char **call, const char *what)
{
    *call = what;
    const int saved = errno;
    ::close(fd);
    errno = saved;
    return -1;
}

} // namespace

bool isStandardRate(unsigned rate)
{
    return findBaud(rate) != nullptr;
}

const char *standardRates()
{
    return "1200, 2400, 4800, 9600, 19200, 38400, 57600, 115200, 230400, 460800 or 921600";
}

int openSerial(const std::string &path, int accessMode, unsigned rate, const char **call)
{
    *call = "open()";
    const BaudRate *baud = findBaud(rate);
    if (!baud) {
        errno = EINVAL;
        return -1;
    }
    const int fd = ::open(path.c_str(), accessMode | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0)
        return -1;
    if (isatty(fd)) {
        termios tio{};
        if (tcgetattr(fd, &tio) != 0)
            return failClosing(fd, call, "tcgetattr()");
        cfmakeraw(&tio);
        tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS | CSIZE);
        tio.c_cflag |= CS8 | CLOCAL | ((accessMode & O_ACCMODE) != O_WRONLY ? CREAD : 0);
        tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
        cfsetispeed(&tio, baud->speed);
        cfsetospeed(&tio, baud->speed);
        if (tcsetattr(fd, TCSANOW, &tio) != 0)
            return failClosing(fd, call, "tcsetattr()");
    }
    return fd;
}

} // namespace chtserial
