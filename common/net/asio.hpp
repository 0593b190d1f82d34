// The parts of Boost.Asio the project uses, in one place.
// NOTE: Boost 1.74's <boost/asio.hpp> does not compile under GCC 12 in C++20 mode (its
// awaitable.hpp uses std::exchange without including <utility>); including only the pieces we
// use avoids the coroutine headers altogether.
#pragma once

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/read.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/write.hpp>
