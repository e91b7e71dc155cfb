from http import HTTPStatus
from typing import Any
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.problem import Problem
from ...models.study import Study
from ...types import UNSET, Response, Unset


def _get_kwargs(
    id: str,
    *,
    fail_if: str | Unset = UNSET,
) -> dict[str, Any]:

    params: dict[str, Any] = {}

    params["fail_if"] = fail_if

    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/api/v1/studies/{id}".format(
            id=quote(str(id), safe=""),
        ),
        "params": params,
    }

    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Problem | Study | None:
    if response.status_code == 200:
        response_200 = Study.from_dict(response.json())

        return response_200

    if response.status_code == 400:
        response_400 = Problem.from_dict(response.json())

        return response_400

    if response.status_code == 404:
        response_404 = Problem.from_dict(response.json())

        return response_404

    if response.status_code == 414:
        response_414 = Problem.from_dict(response.json())

        return response_414

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[Problem | Study]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    fail_if: str | Unset = UNSET,
) -> Response[Problem | Study]:
    """A study: status, progress, members (each with its simulation and metrics) and the model's
    summary of the members done so far; with `fail_if`, the gate.

    Args:
        id (str):
        fail_if (str | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | Study]
    """

    kwargs = _get_kwargs(
        id=id,
        fail_if=fail_if,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    fail_if: str | Unset = UNSET,
) -> Problem | Study | None:
    """A study: status, progress, members (each with its simulation and metrics) and the model's
    summary of the members done so far; with `fail_if`, the gate.

    Args:
        id (str):
        fail_if (str | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | Study
    """

    return sync_detailed(
        id=id,
        client=client,
        fail_if=fail_if,
    ).parsed


async def asyncio_detailed(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    fail_if: str | Unset = UNSET,
) -> Response[Problem | Study]:
    """A study: status, progress, members (each with its simulation and metrics) and the model's
    summary of the members done so far; with `fail_if`, the gate.

    Args:
        id (str):
        fail_if (str | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | Study]
    """

    kwargs = _get_kwargs(
        id=id,
        fail_if=fail_if,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    fail_if: str | Unset = UNSET,
) -> Problem | Study | None:
    """A study: status, progress, members (each with its simulation and metrics) and the model's
    summary of the members done so far; with `fail_if`, the gate.

    Args:
        id (str):
        fail_if (str | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | Study
    """

    return (
        await asyncio_detailed(
            id=id,
            client=client,
            fail_if=fail_if,
        )
    ).parsed
